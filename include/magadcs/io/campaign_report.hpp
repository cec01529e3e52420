// The report of a campaign: its statistics (io/campaign_json.hpp) written as JSON and drawn by
// tools/report/campaign_report.py (histograms, empirical CDFs, scatter plots against each
// dispersed value, the percentiles with their intervals, the worst runs and their rerun
// commands). The script is compiled into the library (cmake/embed_text.cmake) and run from a
// temporary folder by /usr/bin/python3 (with matplotlib), so an installed magadcs reads nothing
// from the source tree; MAGADCS_CAMPAIGN_REPORT_SCRIPT names one to run instead (a developer
// editing it).
#pragma once

#include <optional>
#include <string>

#include "magadcs/io/campaign_json.hpp"

namespace magadcs::io {

struct CampaignReportOptions {
  CampaignStatisticsOptions statistics;     // its campaign_dir is replaced by the one below
  std::optional<std::string> campaign_dir;  // for the rerun commands; default: campaign.json's folder
  std::string title;                        // default: "Campaign SCENARIO"
};

struct CampaignReportFiles {
  std::string statistics_json;  // OUT/statistics.json
  std::string html;             // OUT/campaign_report.html (plots in OUT/plots/)
};

// Reads campaign_json (load_campaign_json), writes out_dir/statistics.json
// (campaign_statistics_json, indented, written whole or not at all) and runs the script on both.
// Throws Error for a campaign.json load_campaign_json refuses, an out_dir that cannot be
// created or written, and a script that fails (its exit status; its own message on stderr).
CampaignReportFiles write_campaign_report(const std::string& campaign_json, const std::string& out_dir,
                                          const CampaignReportOptions& options = {});

}  // namespace magadcs::io
