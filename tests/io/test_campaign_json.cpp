// campaign.json (io/campaign_json.hpp): a table read, its statistics as JSON (the numbers
// themselves are checked against numpy and scipy in tests/design/test_campaign_stats.cpp and,
// through the report, in tests/report/campaign_report_test.py), and every bad input refused
// with an error naming the source and the field.
#include "magadcs/io/campaign_json.hpp"

#include <gtest/gtest.h>

#include "support.hpp"

namespace magadcs::io {
namespace {

using nlohmann::json;

const char* const kGood = R"({
  "scenario": "cubesat", "seed": 42,
  "runs": [
    {"index": 0, "dispersed": {"residual_dipole_Am2": 0.01, "w0_degps": 0.5},
     "figures": {"settling_time_s": 1200.0, "peak_moment_Am2": 0.10}, "failure": null},
    {"index": 1, "dispersed": {"residual_dipole_Am2": 0.03, "w0_degps": 0.1},
     "figures": {"settling_time_s": null, "peak_moment_Am2": 0.20}, "failure": null},
    {"index": 2, "dispersed": {"residual_dipole_Am2": 0.02, "w0_degps": 0.9},
     "figures": {"settling_time_s": 1500.0, "peak_moment_Am2": 0.15}, "failure": null},
    {"index": 3, "dispersed": {"residual_dipole_Am2": 0.05, "w0_degps": 0.2},
     "figures": {"settling_time_s": null, "peak_moment_Am2": null}, "failure": "integration diverged"},
    {"index": 7, "dispersed": {"residual_dipole_Am2": 0.04, "w0_degps": 0.4},
     "figures": {"settling_time_s": 1800.0, "peak_moment_Am2": 0.12}}
  ]})";

TEST(CampaignJson, ReadsTheTableAndGivesItsStatistics) {
  const CampaignTable t = parse_campaign_json(kGood, "good.json");
  EXPECT_EQ(t.scenario, "cubesat");
  EXPECT_EQ(t.seed, 42u);
  ASSERT_EQ(t.runs.size(), 5u);
  EXPECT_EQ(t.runs[4].index, 7);
  EXPECT_FALSE(t.runs[1].figures.at("settling_time_s").has_value());
  EXPECT_EQ(t.runs[3].failure, std::optional<std::string>("integration diverged"));
  EXPECT_FALSE(t.runs[4].failure.has_value());

  CampaignStatisticsOptions o;
  o.worst = 2;
  o.campaign_dir = "out/cubesat";
  const json s = campaign_statistics_json(t, o);
  EXPECT_EQ(s["runs"], 5);
  EXPECT_EQ(s["failures"]["count"], 1);
  EXPECT_EQ(s["failures"]["reasons"][0]["reason"], "integration diverged");
  EXPECT_EQ(s["failures"]["reasons"][0]["runs"], json::array({3}));
  EXPECT_EQ(s["dispersed_keys"], json::array({"residual_dipole_Am2", "w0_degps"}));
  const json& st = s["figures"]["settling_time_s"];
  EXPECT_EQ(st["n"], 3);  // the failed run takes part in nothing; run 1 never settled
  EXPECT_EQ(st["n_missing"], 1);
  EXPECT_EQ(st["n_failed"], 1);
  EXPECT_EQ(st["missing_runs"], json::array({1}));
  EXPECT_DOUBLE_EQ(st["mean"].get<double>(), 1500.0);
  EXPECT_DOUBLE_EQ(st["percentiles"][0]["value"].get<double>(), 1500.0);  // p50
  EXPECT_TRUE(st["percentiles"][0]["lower"].is_null());                   // 3 runs: open
  ASSERT_EQ(st["worst"].size(), 2u);
  EXPECT_EQ(st["worst"][0]["index"], 7);
  EXPECT_EQ(st["worst"][0]["value"], 1800.0);
  EXPECT_EQ(st["worst"][0]["dispersed"]["residual_dipole_Am2"], 0.04);
  EXPECT_EQ(st["worst"][0]["rerun"], "magadcs campaign rerun out/cubesat --run 7");
  EXPECT_EQ(st["worst"][1]["index"], 2);
  // settling time rises with the residual dipole in the three that settled: rho = 1
  EXPECT_DOUBLE_EQ(st["spearman"]["residual_dipole_Am2"]["rho"].get<double>(), 1.0);
  EXPECT_EQ(st["spearman"]["residual_dipole_Am2"]["n"], 3);
  EXPECT_EQ(s["figures"]["peak_moment_Am2"]["n"], 4);
  // the failure (run 3) had the largest dipole: rho of the indicator with it is positive
  EXPECT_GT(s["failures"]["spearman"]["residual_dipole_Am2"]["rho"].get<double>(), 0.5);
  EXPECT_EQ(s["failures"]["spearman"]["residual_dipole_Am2"]["n"], 5);
  // a folder with a space and a quote, quoted for the shell
  o.campaign_dir = "my runs/it's";
  EXPECT_EQ(campaign_statistics_json(t, o)["figures"]["settling_time_s"]["worst"][0]["rerun"],
            "magadcs campaign rerun 'my runs/it'\\''s' --run 7");
}

TEST(CampaignJson, BadInputIsRefusedNamingTheSourceAndField) {
  auto bad = [](const std::string& from, const std::string& to) {
    return test::replace_first(kGood, from, to);
  };
  test::expect_error([] { (void)parse_campaign_json(R"({"scenario": "x", "seed": 1, "runs": [)", "c.json"); },
                     {"c.json", "malformed JSON"});
  test::expect_error([] { (void)parse_campaign_json("[1, 2]", "c.json"); },
                     {"c.json", "top level is an array"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("index": 2, )", ""), "c.json"); },
                     {"c.json", "runs[2].index: missing"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("index": 7)", R"("index": 2)"), "c.json"); },
                     {"c.json", "runs[4].index: 2 is also the index of runs[2]"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("index": 2)", R"("index": -2)"), "c.json"); },
                     {"runs[2].index: -2 is not a non-negative integer"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("index": 2)", R"("index": 2.5)"), "c.json"); },
                     {"runs[2].index: 2.5 is not a non-negative integer"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("index": 2)", R"("index": "2")"), "c.json"); },
                     {"runs[2].index: \"2\" is not a non-negative integer"});
  test::expect_error(
      [&] {
        (void)parse_campaign_json(bad(R"("residual_dipole_Am2": 0.03)", R"("residual_dipole_Am2": "big")"),
                                  "c.json");
      },
      {"c.json", "runs[1].dispersed.residual_dipole_Am2: \"big\" is a string, not a number"});
  test::expect_error(
      [&] {
        (void)parse_campaign_json(bad(R"("peak_moment_Am2": 0.15)", R"("peak_moment_Am2": true)"), "c.json");
      },
      {"c.json", "runs[2].figures.peak_moment_Am2: true is a boolean, not a number"});
  test::expect_error(
      [&] {
        (void)parse_campaign_json(bad(R"("failure": "integration diverged")", R"("failure": 3)"), "c.json");
      },
      {"runs[3].failure: a number, not a string or null"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("seed": 42)", R"("seed": -1)"), "c.json"); },
                     {"c.json", "seed: -1 is not a non-negative integer"});
  test::expect_error([&] { (void)parse_campaign_json(bad(R"("scenario": "cubesat", )", ""), "c.json"); },
                     {"c.json", "scenario: missing"});
  test::expect_error(
      [] { (void)parse_campaign_json(R"({"scenario": "x", "seed": 1, "runs": {}})", "c.json"); },
      {"c.json", "runs: an object, not an array"});
  test::expect_error([] { (void)load_campaign_json("/nonexistent/campaign.json"); },
                     {"/nonexistent/campaign.json", "cannot read"});
  // the options
  const CampaignTable t = parse_campaign_json(kGood, "good.json");
  for (double c : {0.0, 1.0, 2.0}) {
    CampaignStatisticsOptions o;
    o.statistics.confidence = c;
    test::expect_error([&] { (void)campaign_statistics_json(t, o); }, {"confidence", "is outside (0, 1)"});
  }
  CampaignStatisticsOptions o;
  o.statistics.percentiles = {-1.0};
  test::expect_error([&] { (void)campaign_statistics_json(t, o); }, "percentile -1 is outside [0, 100]");
}

}  // namespace
}  // namespace magadcs::io
