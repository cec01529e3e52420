// A campaign's table of runs as `magadcs campaign export DIR` writes it (DIR/campaign.json), and
// the statistics of its summary figures as JSON (design/campaign_stats.hpp states the
// estimators; docs/campaign.md the keys).
//
// campaign.json:
//   {"scenario": NAME, "seed": S,
//    "runs": [{"index": I, "dispersed": {"KEY": VALUE, ...},
//              "figures": {"NAME": VALUE or null, ...}, "failure": null or "MESSAGE"}, ...]}
// index a non-negative integer, unique; dispersed values numbers; a figure null where it is
// undefined (a run that never settled); failure the reason a run did not finish.
//
// The statistics are an nlohmann::json value: include this header where nlohmann-json (Debian
// nlohmann-json3-dev) is, as io/json_matrix.hpp.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/design/campaign_stats.hpp"

namespace magadcs::io {

struct CampaignRun {
  std::int64_t index = 0;
  std::map<std::string, double> dispersed;               // key -> the value the run applied
  std::map<std::string, std::optional<double>> figures;  // name -> value (nullopt: undefined)
  std::optional<std::string> failure;                    // why the run did not finish
};

struct CampaignTable {
  std::string scenario;
  std::uint64_t seed = 0;
  std::vector<CampaignRun> runs;  // in the file's order
};

// Throws Error "SOURCE: FIELD: cause" for malformed JSON, a missing or mistyped field (runs[3].index),
// duplicate indices, a non-numeric dispersed value or figure.
CampaignTable parse_campaign_json(const std::string& text, const std::string& source);
// The file read and parsed (Error naming the file where it cannot be read).
CampaignTable load_campaign_json(const std::string& path);

struct CampaignStatisticsOptions {
  control::StatisticsOptions statistics;  // percentiles, their confidence, bins
  std::size_t worst = 10;                 // runs listed per figure
  std::string campaign_dir = "DIR";       // as the rerun command names it
};

// Per figure (every name any run has, sorted): n, n_missing, mean, sd, min, max, the percentiles
// with their intervals, histogram, ECDF, the worst runs (largest values: index, value, their
// dispersed values, the command that reruns them), the runs where it is undefined, and its
// Spearman correlation with each dispersed key. Runs that failed take part in no figure; they
// are counted and their reasons grouped under "failures", with the Spearman correlation of each
// key with the failure indicator (1 failed, 0 not): which dispersion drives the failures. The
// rerun commands quote campaign_dir for a POSIX shell where it needs it. Throws Error for a confidence outside
// (0, 1) or a percentile outside [0, 100].
nlohmann::json campaign_statistics_json(const CampaignTable& t, const CampaignStatisticsOptions& o = {});

}  // namespace magadcs::io
