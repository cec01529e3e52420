// campaign.json read, and the statistics of its figures written (io/campaign_json.hpp).
#include "magadcs/io/campaign_json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "magadcs/error.hpp"

namespace magadcs::io {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the value as JSON, null where it is NaN or infinite (an open bound, an undefined figure)
json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string kind(const json& v) {
  return v.is_null()      ? "null"
         : v.is_boolean() ? "a boolean"
         : v.is_string()  ? "a string"
         : v.is_array()   ? "an array"
         : v.is_object()  ? "an object"
                          : "a number";
}

double number(const json& v, const std::string& where) {
  if (!v.is_number()) throw Error(where + ": " + shown(v) + " is " + kind(v) + ", not a number");
  return v.get<double>();
}

// a word for a POSIX shell: as it is where it holds only safe characters, else in single quotes
std::string shell_word(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-./=:@%+,") ==
          std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

CampaignTable parse_campaign_json(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(source + ": malformed JSON: " + e.what());
  }
  if (!doc.is_object()) throw Error(source + ": the top level is " + kind(doc) + ", not an object");
  CampaignTable t;
  const std::string at = source + ": ";
  if (!doc.contains("scenario") || !doc["scenario"].is_string())
    throw Error(at + "scenario: missing, or not a string");
  t.scenario = doc["scenario"].get<std::string>();
  if (!doc.contains("seed") || !doc["seed"].is_number_unsigned())
    throw Error(at + "seed: " +
                (doc.contains("seed") ? shown(doc["seed"]) + " is not a non-negative integer" : "missing"));
  t.seed = doc["seed"].get<std::uint64_t>();
  if (!doc.contains("runs") || !doc["runs"].is_array())
    throw Error(at + "runs: " + (doc.contains("runs") ? kind(doc["runs"]) + ", not an array" : "missing"));
  std::map<std::int64_t, std::size_t> seen;  // index -> its position in runs
  const json& runs = doc["runs"];
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json& r = runs[k];
    const std::string where = at + "runs[" + std::to_string(k) + "]";
    if (!r.is_object()) throw Error(where + ": " + kind(r) + ", not an object");
    CampaignRun run;
    if (!r.contains("index")) throw Error(where + ".index: missing");
    const json& i = r["index"];
    if (!i.is_number_unsigned())  // nlohmann keeps a non-negative integer as unsigned
      throw Error(where + ".index: " + shown(i) + " is not a non-negative integer");
    if (i.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw Error(where + ".index: " + shown(i) + " is too large");
    run.index = i.get<std::int64_t>();
    if (const auto [it, fresh] = seen.emplace(run.index, k); !fresh)
      throw Error(where + ".index: " + std::to_string(run.index) + " is also the index of runs[" +
                  std::to_string(it->second) + "]");
    if (r.contains("dispersed")) {
      const json& d = r["dispersed"];
      if (!d.is_object()) throw Error(where + ".dispersed: " + kind(d) + ", not an object");
      for (const auto& [key, v] : d.items()) run.dispersed[key] = number(v, where + ".dispersed." + key);
    }
    if (r.contains("figures")) {
      const json& f = r["figures"];
      if (!f.is_object()) throw Error(where + ".figures: " + kind(f) + ", not an object");
      for (const auto& [name, v] : f.items())
        run.figures[name] =
            v.is_null() ? std::nullopt : std::optional<double>(number(v, where + ".figures." + name));
    }
    if (r.contains("failure") && !r["failure"].is_null()) {
      if (!r["failure"].is_string())
        throw Error(where + ".failure: " + kind(r["failure"]) + ", not a string or null");
      run.failure = r["failure"].get<std::string>();
    }
    t.runs.push_back(std::move(run));
  }
  return t;
}

CampaignTable load_campaign_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot read");
  std::stringstream s;
  s << f.rdbuf();
  if (f.bad()) throw Error(path + ": read failed");
  return parse_campaign_json(s.str(), path);
}

json campaign_statistics_json(const CampaignTable& t, const CampaignStatisticsOptions& o) {
  const control::StatisticsOptions& so = o.statistics;
  // checked here also for a campaign without figures
  if (!(so.confidence > 0.0 && so.confidence < 1.0))
    throw Error("confidence: " + format_number(so.confidence) + " is outside (0, 1)");
  std::set<std::string> names, keys;
  for (const CampaignRun& r : t.runs) {
    for (const auto& [n, v] : r.figures) names.insert(n);
    for (const auto& [k, v] : r.dispersed) keys.insert(k);
  }
  // the dispersed values of the runs that finished, NaN where a run lacks the key
  std::vector<const CampaignRun*> done;
  json failures = json::array();
  std::map<std::string, std::vector<std::int64_t>> reasons;
  for (const CampaignRun& r : t.runs) {
    if (r.failure)
      reasons[*r.failure].push_back(r.index);
    else
      done.push_back(&r);
  }
  for (const auto& [why, runs] : reasons)
    failures.push_back({{"reason", why}, {"count", runs.size()}, {"runs", runs}});
  std::map<std::string, std::vector<double>> key_values;
  for (const std::string& k : keys)
    for (const CampaignRun* r : done) {
      const auto it = r->dispersed.find(k);
      key_values[k].push_back(it == r->dispersed.end() ? kNaN : it->second);
    }

  json figures = json::object();
  for (const std::string& name : names) {
    std::vector<double> x;
    json missing = json::array();
    for (const CampaignRun* r : done) {
      const auto it = r->figures.find(name);
      const bool defined = it != r->figures.end() && it->second.has_value();
      x.push_back(defined ? *it->second : kNaN);
      if (!defined) missing.push_back(r->index);
    }
    const control::FigureStatistics s = control::figure_statistics(x, so, name);
    json f;
    f["n"] = s.n;
    f["n_missing"] = s.n_missing;
    f["n_failed"] = t.runs.size() - done.size();
    f["missing_runs"] = missing;
    f["mean"] = number_or_null(s.mean);
    f["sd"] = number_or_null(s.sd);
    f["min"] = number_or_null(s.min);
    f["max"] = number_or_null(s.max);
    json pct = json::array();
    for (const control::PercentileInterval& p : s.percentiles)
      pct.push_back({{"p", p.p_percent},
                     {"value", p.value},
                     {"lower", number_or_null(p.lower)},
                     {"upper", number_or_null(p.upper)},
                     {"lower_rank", p.lower_rank ? json(*p.lower_rank) : json(nullptr)},
                     {"upper_rank", p.upper_rank ? json(*p.upper_rank) : json(nullptr)},
                     {"coverage", p.coverage}});
    f["percentiles"] = pct;
    f["histogram"] = {{"edges", s.histogram.edges}, {"counts", s.histogram.counts}};
    f["ecdf"] = {{"x", s.ecdf_x}, {"p", s.ecdf_p}};
    json worst = json::array();
    for (std::size_t i : control::largest(x, o.worst)) {
      const CampaignRun& r = *done[i];
      worst.push_back({{"index", r.index},
                       {"value", x[i]},
                       {"dispersed", r.dispersed},
                       {"rerun", "magadcs campaign rerun " + shell_word(o.campaign_dir) + " --run " +
                                     std::to_string(r.index)}});
    }
    f["worst"] = worst;
    json corr = json::object();
    for (const std::string& k : keys) {
      const control::Correlation c = control::spearman(x, key_values[k]);
      corr[k] = {{"n", c.n}, {"rho", number_or_null(c.rho)}, {"p_value", number_or_null(c.p_value)}};
    }
    f["spearman"] = corr;
    figures[name] = f;
  }

  // which dispersion drives the failures: Spearman of each key with the failed runs' indicator
  // (1 failed, 0 finished) over all runs
  json drivers = json::object();
  for (const std::string& k : keys) {
    std::vector<double> failed, value;
    for (const CampaignRun& r : t.runs) {
      failed.push_back(r.failure ? 1.0 : 0.0);
      const auto it = r.dispersed.find(k);
      value.push_back(it == r.dispersed.end() ? kNaN : it->second);
    }
    const control::Correlation c = control::spearman(failed, value);
    drivers[k] = {{"n", c.n}, {"rho", number_or_null(c.rho)}, {"p_value", number_or_null(c.p_value)}};
  }

  json doc;
  doc["scenario"] = t.scenario;
  doc["seed"] = t.seed;
  doc["runs"] = t.runs.size();
  doc["confidence"] = so.confidence;
  doc["estimators"] = {
      {"percentile", "numpy.percentile, method linear (Hyndman-Fan type 7)"},
      {"interval", "order statistics, equal tails of at most (1 - confidence)/2 each by the binomial CDF"},
      {"sd", "sample, n - 1"},
      {"histogram", "numpy.histogram_bin_edges, bins auto (min of Freedman-Diaconis and Sturges)"},
      {"correlation", "Spearman rho (mean ranks for ties), p-value by Student's t, n - 2 dof"}};
  doc["dispersed_keys"] = keys;
  doc["failures"] = {{"count", t.runs.size() - done.size()}, {"reasons", failures}, {"spearman", drivers}};
  doc["figures"] = figures;
  return doc;
}

}  // namespace magadcs::io
