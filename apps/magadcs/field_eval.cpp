// magadcs field: the evaluation of one point and the CSV reader (field_eval.hpp).
#include "field_eval.hpp"

#include <charconv>
#include <cstdio>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>

namespace magadcs::cli {
namespace {

// A decimal number, as the coefficient loaders read them (std::from_chars): an optional sign,
// digits with an optional point and exponent. A subnormal such as 1e-320 is a number; hex
// (0x10), "inf" and "nan" are not (std::stod read 0x10 as 16 and refused 1e-320).
double parse_number(const std::string& s, const std::string& column) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  while (e > b && (e[-1] == ' ' || e[-1] == '\r')) --e;
  if (e - b > 1 && *b == '+' && b[1] != '-') ++b;
  double v = 0;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) throw Error("column " + column + ": '" + s + "' is out of range");
  if (ec != std::errc() || p != e || b == e)
    throw Error("column " + column + ": '" + s + "' is not a number");
  if (!std::isfinite(v)) throw Error("column " + column + ": '" + s + "' is not finite");
  return v;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

// A value of the output: %.6f up to 1e15 (nT, degrees, years: the field's own digits), the
// shortest round-trip form beyond, where %.6f would print hundreds of digits (a fixed buffer cut
// 1e300 to a wrong number). Non-finite values never reach it (Evaluator::evaluate refuses them).
std::string format_value(double v) { return std::abs(v) < 1e15 ? format_fixed(v, 6) : format_round_trip(v); }

int run_single(const FieldArgs& a, Evaluator& ev, std::ostream& out, std::ostream& err) {
  Query q;
  const bool geodetic = a.lat_deg || a.alt_km;
  const bool geocentric = a.r_km || a.colat_deg;
  if (geodetic && geocentric)
    throw Error("give either --lat/--lon/--alt-km or --r-km/--colat/--lon, not both");
  if (!a.lon_deg) throw Error("--lon is required for a single point");
  if (geodetic) {
    if (!a.lat_deg || !a.alt_km) throw Error("a geodetic point needs --lat, --lon and --alt-km");
    q = {true, *a.lat_deg, *a.lon_deg, *a.alt_km, std::nullopt, 0};
  } else {
    if (!a.r_km || !a.colat_deg) throw Error("a geocentric point needs --r-km, --colat and --lon");
    q = {false, *a.r_km, *a.colat_deg, *a.lon_deg, std::nullopt, 0};
  }
  if (a.year && !a.date.empty()) throw Error("give either --date or --year, not both");
  if (!a.date.empty()) {
    q.epoch = Epoch::parse(a.date);
    q.year = q.epoch->decimal_year();
  } else if (a.year) {
    q.year = Epoch::from_decimal_year(*a.year).decimal_year();
  } else {
    throw Error("--date or --year is required");
  }
  std::string warn;
  const auto v = ev.evaluate_finite(q, warn);
  if (!warn.empty()) err << "warning: " << warn << "\n";
  const auto cols = ev.output_columns();
  if (a.format == "json") {
    nlohmann::ordered_json j;
    j["year"] = q.year;
    for (std::size_t i = 0; i < cols.size(); ++i) j[cols[i]] = v[i];
    out << j.dump(2) << "\n";
  } else {
    std::string head = "year";
    std::string row = format_value(q.year);
    for (std::size_t i = 0; i < cols.size(); ++i) {
      head += "," + cols[i];
      row += "," + format_value(v[i]);
    }
    out << head << "\n" << row << "\n";
  }
  return 0;
}

int run_csv(const FieldArgs& a, Evaluator& ev, std::istream& in, const std::string& source, std::ostream& out,
            std::ostream& err) {
  std::string line;
  int lineno = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    // a UTF-8 byte-order mark (spreadsheets write one) is not part of the first column's name
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t")] != '#')
      break;
  }
  if (lineno == 0 || line.empty())
    throw Error(source + ": no header line (expected e.g. 'lat_deg,lon_deg,alt_km,date')");
  header = split_csv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) {
    static const char* known[] = {"lat_deg", "lon_deg", "alt_km", "r_km", "colat_deg", "date", "year"};
    bool ok = false;
    for (const char* k : known) ok = ok || header[i] == k;
    if (!ok) {
      throw Error(source + ":" + std::to_string(lineno) + ": unknown column '" + header[i] +
                  "' (known: lat_deg, lon_deg, alt_km, r_km, colat_deg, date, year)");
    }
    if (!col.emplace(header[i], i).second) {
      throw Error(source + ":" + std::to_string(lineno) + ": column '" + header[i] + "' appears twice");
    }
  }
  const bool geodetic = col.count("lat_deg") && col.count("alt_km") && col.count("lon_deg");
  const bool geocentric = col.count("r_km") && col.count("colat_deg") && col.count("lon_deg");
  if (geodetic == geocentric) {
    throw Error(source + ":" + std::to_string(lineno) +
                ": the header must name either lat_deg,lon_deg,alt_km (geodetic) or r_km,colat_deg,lon_deg "
                "(geocentric)");
  }
  if (col.count("date") == col.count("year")) {
    throw Error(source + ":" + std::to_string(lineno) +
                ": the header must name one time column, date or year");
  }
  const auto outcols = ev.output_columns();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (a.format == "csv") {
    std::string head;
    for (const auto& h : header) head += (head.empty() ? "" : ",") + h;
    for (const auto& c : outcols) head += "," + c;
    out << head << "\n";
  }
  int failed = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const auto f = split_csv(line);
      if (f.size() != header.size()) {
        throw Error(std::to_string(f.size()) + " fields, the header names " + std::to_string(header.size()));
      }
      auto num = [&](const char* c) { return parse_number(f[col.at(c)], c); };
      Query q;
      q.geodetic = geodetic;
      if (geodetic) {
        q.a = num("lat_deg");
        q.b = num("lon_deg");
        q.c = num("alt_km");
      } else {
        q.a = num("r_km");
        q.b = num("colat_deg");
        q.c = num("lon_deg");
      }
      if (col.count("date")) {
        q.epoch = Epoch::parse(f[col.at("date")]);
        q.year = q.epoch->decimal_year();
      } else {
        q.year = num("year");
        (void)Epoch::from_decimal_year(q.year);  // range check
      }
      std::string warn;
      const auto v = ev.evaluate_finite(q, warn);
      if (!warn.empty()) err << "warning: line " << lineno << ": " << warn << "\n";
      if (a.format == "csv") {
        std::string row;
        for (const auto& s : f) row += (row.empty() ? "" : ",") + s;
        for (double x : v) row += "," + format_value(x);
        out << row << "\n";
      } else {
        nlohmann::ordered_json j;
        j["line"] = lineno;
        for (std::size_t i = 0; i < header.size(); ++i) {
          if (header[i] == "date")
            j[header[i]] = f[i];
          else
            j[header[i]] = parse_number(f[i], header[i]);
        }
        if (!col.count("year")) j["year"] = q.year;
        for (std::size_t i = 0; i < outcols.size(); ++i) j[outcols[i]] = v[i];
        rows.push_back(std::move(j));
      }
    } catch (const Error& e) {
      ++failed;
      err << "error: " << source << ":" << lineno << ": " << e.what() << "\n";
    }
  }
  if (a.format == "json") out << rows.dump(2) << "\n";
  if (failed > 0) {
    err << "error: " << failed << " line" << (failed > 1 ? "s" : "") << " failed\n";
    return 1;
  }
  return 0;
}

}  // namespace magadcs::cli
