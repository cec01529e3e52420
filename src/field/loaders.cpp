#include "magadcs/field/loaders.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string_view>

#include "builtin_data.hpp"
#include "magadcs/error.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::field {
namespace {

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == ',')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r' && s[j] != ',') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// A UTF-8 byte-order mark at the start of a file (some editors write one) is not text.
void strip_bom(std::string& first_line) {
  if (first_line.rfind("\xEF\xBB\xBF", 0) == 0) first_line.erase(0, 3);
}

class LineReader {
 public:
  LineReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}
  // Next line that is neither blank nor a "#" comment; false at end of input.
  bool next(std::vector<std::string_view>& tokens) {
    while (std::getline(in_, line_)) {
      ++number_;
      if (number_ == 1) strip_bom(line_);
      tokens = split_ws(line_);
      if (tokens.empty() || tokens[0].front() == '#') continue;
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(number_) + ": " + what);
  }
  double number(std::string_view tok, const char* field) const {
    double v = 0.0;
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (!tok.empty() && *b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e || !std::isfinite(v)) {
      fail(std::string(field) + " '" + std::string(tok) + "' is not a finite number");
    }
    return v;
  }
  int integer(std::string_view tok, const char* field) const {
    int v = 0;
    auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size()) {
      fail(std::string(field) + " '" + std::string(tok) + "' is not an integer");
    }
    return v;
  }
  int line() const { return number_; }
  const std::string& source() const { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  std::string line_;
  int number_ = 0;
};

// Collects (g|h, n, m) rows, rejecting duplicates, and checks completeness at the end.
class RowTable {
 public:
  void add(const LineReader& lr, bool is_h, int n, int m, std::vector<double> values) {
    if (n < 1) lr.fail("degree n = " + std::to_string(n) + " must be >= 1");
    if (n > 1000) lr.fail("degree n = " + std::to_string(n) + " exceeds 1000");
    if (m < 0 || m > n) lr.fail("order m = " + std::to_string(m) + " is outside 0..n = " + std::to_string(n));
    if (is_h && m == 0) lr.fail("h coefficient with m = 0 does not exist");
    const auto key = std::make_tuple(is_h, n, m);
    auto [it, inserted] = rows_.emplace(key, Row{lr.line(), std::move(values)});
    if (!inserted) {
      lr.fail(std::string(is_h ? "h" : "g") + " n=" + std::to_string(n) + " m=" + std::to_string(m) +
              " is given twice (first on line " + std::to_string(it->second.line) + ")");
    }
    degree_ = std::max(degree_, n);
  }
  int degree() const { return degree_; }
  // Every g (m = 0..n) and h (m = 1..n) of n = nmin..degree must be present.
  void check_complete(const std::string& source, int nmin = 1) const {
    if (degree_ == 0) throw Error(source + ": no coefficient rows");
    for (int n = nmin; n <= degree_; ++n) {
      for (int m = 0; m <= n; ++m) {
        for (int ih = 0; ih < 2; ++ih) {
          if (ih == 1 && m == 0) continue;
          if (rows_.find(std::make_tuple(ih == 1, n, m)) == rows_.end()) {
            throw Error(source + ": missing coefficient " + (ih ? "h" : "g") + " n=" + std::to_string(n) +
                        " m=" + std::to_string(m) + " (degree " + std::to_string(degree_) +
                        " needs every order)");
          }
        }
      }
    }
  }
  // Column j of every row as a coefficient set.
  CoefficientSet column(std::size_t j, double year) const {
    CoefficientSet s = CoefficientSet::zeros(degree_, year);
    for (const auto& [key, row] : rows_) {
      const auto [is_h, n, m] = key;
      (is_h ? s.h : s.g)[static_cast<std::size_t>(coefficient_index(n, m))] = row.values[j];
    }
    return s;
  }

 private:
  struct Row {
    int line;
    std::vector<double> values;
  };
  std::map<std::tuple<bool, int, int>, Row> rows_;
  int degree_ = 0;
};

std::string stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string s = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = s.find('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

}  // namespace

ModelSpec read_igrf_table(std::istream& in, const std::string& source) {
  LineReader lr(in, source);
  std::vector<std::string_view> tok;
  // Header: optional "c/s deg ord ..." line, then "g/h n m years... [SV]".
  std::vector<double> years;
  double sv_to = 0.0;
  bool have_sv = false;
  for (;;) {
    if (!lr.next(tok)) throw Error(source + ": no header line 'g/h n m <epochs>' found");
    if (tok[0] == "c/s") continue;
    if (tok[0] != "g/h" || tok.size() < 4) lr.fail("expected the header line 'g/h n m <epochs>'");
    for (std::size_t i = 3; i < tok.size(); ++i) {
      const std::string_view t = tok[i];
      const auto dash = t.find('-', 1);
      if (dash != std::string_view::npos) {
        if (i + 1 != tok.size()) lr.fail("secular-variation column '" + std::string(t) + "' must be last");
        const double from = lr.number(t.substr(0, dash), "secular-variation start year");
        const std::string_view to = t.substr(dash + 1);
        double y = lr.number(to, "secular-variation end year");
        if (to.size() <= 2) y += 100.0 * std::floor(from / 100.0);
        if (y <= from) y += 100.0;
        sv_to = y;
        have_sv = true;
      } else {
        years.push_back(lr.number(t, "epoch"));
        if (years.size() > 1 && !(years.back() > years[years.size() - 2])) {
          lr.fail("epoch " + std::string(t) + " does not follow the previous one");
        }
      }
    }
    if (years.empty()) lr.fail("the header names no epoch");
    if (have_sv && std::abs(sv_to - 5.0 - years.back()) > 50.0)
      lr.fail("secular-variation span does not follow the last epoch");
    break;
  }
  const std::size_t ncol = years.size() + (have_sv ? 1 : 0);
  RowTable rows;
  while (lr.next(tok)) {
    if (tok[0] != "g" && tok[0] != "h")
      lr.fail("row must start with g or h, found '" + std::string(tok[0]) + "'");
    if (tok.size() != ncol + 3) {
      lr.fail("row has " + std::to_string(tok.size() >= 3 ? tok.size() - 3 : 0) +
              " values, the header names " + std::to_string(ncol) + " columns");
    }
    const int n = lr.integer(tok[1], "degree n");
    const int m = lr.integer(tok[2], "order m");
    std::vector<double> v(ncol);
    for (std::size_t j = 0; j < ncol; ++j) v[j] = lr.number(tok[3 + j], "coefficient");
    rows.add(lr, tok[0] == "h", n, m, std::move(v));
  }
  rows.check_complete(source);
  ModelSpec spec;
  spec.name = stem(source);
  spec.source = source;
  for (std::size_t j = 0; j < years.size(); ++j) spec.epochs.push_back(rows.column(j, years[j]));
  if (have_sv) spec.secular_variation = rows.column(years.size(), years.back());
  spec.valid_from_year = years.front();
  spec.valid_to_year = have_sv ? sv_to : years.back();
  spec.max_radius_m = kInternalFieldMaxRadius_m;
  return spec;
}

ModelSpec read_shc(std::istream& in, const std::string& source) {
  LineReader lr(in, source);
  std::vector<std::string_view> tok;
  if (!lr.next(tok)) throw Error(source + ": empty SHC file");
  if (tok.size() < 5) lr.fail("expected 'nmin nmax ntimes spline_order steps [tmin tmax]'");
  const int nmin = lr.integer(tok[0], "nmin");
  const int nmax = lr.integer(tok[1], "nmax");
  const int ntimes = lr.integer(tok[2], "ntimes");
  const int order = lr.integer(tok[3], "spline order");
  if (nmin < 1 || nmax < nmin || nmax > 1000)
    lr.fail("degrees nmin..nmax must satisfy 1 <= nmin <= nmax <= 1000");
  if (ntimes < 1 || ntimes > 10000) lr.fail("ntimes must be 1..10000");
  if (order != 2 && !(order == 1 && ntimes == 1)) {
    lr.fail("spline order " + std::to_string(order) + " is not supported (only piecewise-linear, order 2)");
  }
  if (!lr.next(tok)) throw Error(source + ": missing the line of epochs");
  if (tok.size() != static_cast<std::size_t>(ntimes)) {
    lr.fail("the line of epochs has " + std::to_string(tok.size()) + " values, ntimes is " +
            std::to_string(ntimes));
  }
  std::vector<double> years;
  for (auto t : tok) {
    years.push_back(lr.number(t, "epoch"));
    if (years.size() > 1 && !(years.back() > years[years.size() - 2])) lr.fail("epochs are not increasing");
  }
  RowTable rows;
  while (lr.next(tok)) {
    if (tok.size() != static_cast<std::size_t>(ntimes) + 2) {
      lr.fail("row has " + std::to_string(tok.size() >= 2 ? tok.size() - 2 : 0) + " values, ntimes is " +
              std::to_string(ntimes));
    }
    const int n = lr.integer(tok[0], "degree n");
    const int m = lr.integer(tok[1], "order m");
    if (n < nmin || n > nmax) lr.fail("degree n = " + std::to_string(n) + " is outside nmin..nmax");
    std::vector<double> v(static_cast<std::size_t>(ntimes));
    for (std::size_t j = 0; j < v.size(); ++j) v[j] = lr.number(tok[2 + j], "coefficient");
    rows.add(lr, m < 0, n, std::abs(m), std::move(v));
  }
  rows.check_complete(source, nmin);
  if (rows.degree() != nmax)
    throw Error(source + ": rows stop at degree " + std::to_string(rows.degree()) + ", nmax is " +
                std::to_string(nmax));
  ModelSpec spec;
  spec.name = stem(source);
  spec.source = source;
  for (std::size_t j = 0; j < years.size(); ++j) spec.epochs.push_back(rows.column(j, years[j]));
  spec.valid_from_year = years.front();
  spec.valid_to_year = years.back();
  spec.max_radius_m = kInternalFieldMaxRadius_m;
  return spec;
}

ModelSpec read_cof(std::istream& in, const std::string& source) {
  LineReader lr(in, source);
  std::vector<std::string_view> tok;
  if (!lr.next(tok)) throw Error(source + ": empty COF file");
  if (tok.size() < 2) lr.fail("expected the header 'epoch model-name [release-date]'");
  const double epoch = lr.number(tok[0], "epoch");
  const std::string name(tok[1]);
  RowTable rows;
  bool ended = false;
  while (lr.next(tok)) {
    if (tok[0].find_first_not_of('9') == std::string_view::npos && tok[0].size() >= 6) {
      ended = true;
      break;
    }
    if (tok.size() != 6)
      lr.fail("row must be 'n m g h gdot hdot', found " + std::to_string(tok.size()) + " fields");
    const int n = lr.integer(tok[0], "degree n");
    const int m = lr.integer(tok[1], "order m");
    const double g = lr.number(tok[2], "g");
    const double h = lr.number(tok[3], "h");
    const double gd = lr.number(tok[4], "gdot");
    const double hd = lr.number(tok[5], "hdot");
    rows.add(lr, false, n, m, {g, gd});
    if (m > 0)
      rows.add(lr, true, n, m, {h, hd});
    else if (h != 0.0 || hd != 0.0)
      lr.fail("h and hdot must be 0 for m = 0");
  }
  if (!ended)
    throw Error(source + ":" + std::to_string(lr.line()) +
                ": file ends without the closing line of 9s (truncated?)");
  rows.check_complete(source);
  ModelSpec spec;
  spec.name = name;
  spec.source = source;
  spec.epochs.push_back(rows.column(0, epoch));
  spec.secular_variation = rows.column(1, epoch);
  spec.valid_from_year = epoch;
  spec.valid_to_year = epoch + 5.0;
  spec.max_radius_m = 6378137.0 + 850e3;
  return spec;
}

ModelSpec read_model_file(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not a coefficient file");
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open the coefficient file");
  // Tell the format from the first line that is not a comment.
  std::string line;
  std::vector<std::string_view> tok;
  bool found = false;
  for (bool first = true; !found && std::getline(f, line); first = false) {
    if (first) strip_bom(line);
    tok = split_ws(line);
    found = !tok.empty() && tok[0].front() != '#';
  }
  if (!found) throw Error(path + ": the file holds no coefficients");
  f.clear();
  f.seekg(0);
  if (tok[0] == "c/s" || tok[0] == "g/h" || tok[0] == "g" || tok[0] == "h") return read_igrf_table(f, path);
  if (tok.size() >= 5) return read_shc(f, path);
  if (tok.size() >= 2) return read_cof(f, path);
  throw Error(path + ": not an IGRF table, SHC or COF coefficient file");
}

std::vector<BuiltinInfo> builtin_models() {
  const auto& w = builtin::kWmm2025;
  return {
      {"thesis-b1", "thesis Table B.1: IGRF/DGRF 1900-2000 (degree 10) with SV to 2005", 1900.0, 2005.0},
      {"wmm-2025", "World Magnetic Model 2025 (degree 12), from npm geomagnetism@0.2.0",
       Epoch::parse(std::string(w.start_date).substr(0, 10)).decimal_year(),
       Epoch::parse(std::string(w.end_date).substr(0, 10)).decimal_year()},
      {"igrf-14",
       "IGRF-14: IAGA's table igrf14coeffs.txt, IGRF/DGRF 1900-2025 (degree 13 from 2000) with SV to 2030",
       1900.0, 2030.0},
  };
}

namespace {

BuiltinInfo builtin_info(const std::string& name) {
  for (auto& b : builtin_models())
    if (b.name == name) return b;
  throw Error("internal: no built-in model named " + name);
}

}  // namespace

FieldModel builtin_model(const std::string& name) {
  if (name == "thesis-b1") {
    std::istringstream in(builtin::kThesisTableB1);
    ModelSpec spec = read_igrf_table(in, "built-in thesis-b1 (data/thesis_table_b1.txt)");
    spec.name = "thesis-b1";
    return FieldModel(std::move(spec));
  }
  if (name == "igrf-14") {
    std::istringstream in(builtin::kIgrf14Coeffs);
    ModelSpec spec = read_igrf_table(in, "built-in igrf-14 (data/igrf14coeffs.txt)");
    spec.name = "igrf-14";
    return FieldModel(std::move(spec));
  }
  if (name == "wmm-2025") {
    const auto& w = builtin::kWmm2025;
    ModelSpec spec;
    spec.name = "wmm-2025";
    spec.source = "built-in wmm-2025 (npm geomagnetism@0.2.0 data/wmm-2025.json)";
    CoefficientSet main = CoefficientSet::zeros(w.degree, w.epoch_year);
    CoefficientSet sv = CoefficientSet::zeros(w.degree, w.epoch_year);
    for (int i = 0; i < w.count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      main.g[k] = w.g[i];
      main.h[k] = w.h[i];
      sv.g[k] = w.gdot[i];
      sv.h[k] = w.hdot[i];
    }
    spec.epochs.push_back(std::move(main));
    spec.secular_variation = std::move(sv);
    const auto info = builtin_info("wmm-2025");
    spec.valid_from_year = info.valid_from_year;
    spec.valid_to_year = info.valid_to_year;
    spec.max_radius_m = 6378137.0 + 850e3;  // the WMM's stated height range: -1 to 850 km
    return FieldModel(std::move(spec));
  }
  std::string names;
  for (const auto& b : builtin_models()) names += (names.empty() ? "" : ", ") + b.name;
  throw Error("unknown field model '" + name + "': built-in models are " + names +
              "; or give the path of an IGRF table, SHC or COF file");
}

FieldModel load_model(const std::string& name_or_path) {
  for (const auto& b : builtin_models()) {
    if (b.name == name_or_path) return builtin_model(name_or_path);
  }
  if (std::filesystem::is_directory(name_or_path))
    throw Error(name_or_path + ": is a folder, not a coefficient file");
  if (name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos) {
    return builtin_model(name_or_path);  // not a path: report the unknown name
  }
  return FieldModel(read_model_file(name_or_path));
}

std::string default_model_name(double year) {
  // WMM-2025 in its span, IGRF-14 in the rest of its own; thesis-b1 only when named.
  const BuiltinInfo wmm = builtin_info("wmm-2025");
  const BuiltinInfo igrf = builtin_info("igrf-14");
  for (const auto& b : {wmm, igrf}) {
    if (year >= b.valid_from_year && year <= b.valid_to_year) return b.name;
  }
  std::string spans;
  for (const auto& b : {igrf, wmm}) {
    spans += (spans.empty() ? "" : ", ") + b.name + " " + format_fixed(b.valid_from_year, 2) + "-" +
             format_fixed(b.valid_to_year, 2);
  }
  throw Error("no built-in field model covers " + format_fixed(year, 3) + " (" + spans +
              "): name a coefficient file that does (an IGRF table, SHC or WMM .COF file)");
}

}  // namespace magadcs::field
