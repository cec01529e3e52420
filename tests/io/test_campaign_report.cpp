// The campaign report (io/campaign_report.hpp) on a synthetic campaign of 300 runs with known
// relations (tests/report/make_campaign_fixture.py): the built-in script's page and plots, and
// statistics.json checked number by number against numpy and scipy on the same runs
// (tests/report/check_campaign_report.py, its tolerances stated there); and its failures.
#include "magadcs/io/campaign_report.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>

#include "support.hpp"

namespace magadcs::io {
namespace {

namespace fs = std::filesystem;

bool have_python_stack() {
  return std::system("/usr/bin/python3 -c 'import numpy, scipy, matplotlib' >/dev/null 2>&1") == 0;
}

#define MAGADCS_REQUIRE_PYTHON_STACK()                                                                    \
  do {                                                                                                    \
    if (!have_python_stack())                                                                             \
      GTEST_SKIP() << "/usr/bin/python3 with numpy, scipy and matplotlib is missing: tools/bootstrap.sh " \
                      "installs them";                                                                    \
  } while (0)

struct Folder {
  fs::path path = fs::temp_directory_path() / ("magadcs_campaign_report_" + std::to_string(::getpid()));
  Folder() { fs::create_directories(path); }
  ~Folder() { fs::remove_all(path); }
};

std::string py(const std::string& rel) { return "/usr/bin/python3 '" + test::source_path(rel) + "'"; }

TEST(CampaignReport, WritesPlotsAndPageWithTheNumbersNumpyGives) {
  MAGADCS_REQUIRE_PYTHON_STACK();
  const Folder dir;
  const std::string campaign = (dir.path / "cubesat" / "campaign.json").string();
  fs::create_directories(dir.path / "cubesat");
  int status = 0;
  std::string out = test::run_command(
      py("tests/report/make_campaign_fixture.py") + " '" + campaign + "' 300 2>&1", &status);
  ASSERT_EQ(status, 0) << out;
  const std::string report = (dir.path / "report").string();
  const CampaignReportFiles f = write_campaign_report(campaign, report);
  EXPECT_TRUE(fs::exists(f.html));
  EXPECT_TRUE(fs::exists(f.statistics_json));
  EXPECT_FALSE(fs::exists(f.statistics_json + ".tmp"));
  // the rerun commands name the campaign's folder
  EXPECT_NE(test::read_text(f.statistics_json)
                .find("magadcs campaign rerun " + (dir.path / "cubesat").string() + " --run "),
            std::string::npos);
  out = test::run_command(
      py("tests/report/check_campaign_report.py") + " '" + campaign + "' '" + report + "' 2>&1", &status);
  std::printf("%s", out.c_str());
  EXPECT_EQ(status, 0) << out;
}

TEST(CampaignReport, FailuresAreErrorsNamingTheCause) {
  const Folder dir;
  test::expect_error(
      [&] { (void)write_campaign_report((dir.path / "none.json").string(), (dir.path / "r").string()); },
      {"none.json", "cannot read"});
  const std::string campaign = (dir.path / "campaign.json").string();
  {
    std::ofstream f(campaign);
    f << R"({"scenario": "s", "seed": 1, "runs": [{"index": 0, "figures": {"e_J": 1.0}}, {"index": 0}]})";
  }
  test::expect_error([&] { (void)write_campaign_report(campaign, (dir.path / "r").string()); },
                     {"campaign.json", "runs[1].index: 0 is also the index of runs[0]"});
  {
    std::ofstream f(campaign);
    f << R"({"scenario": "s", "seed": 1, "runs": [{"index": 0, "figures": {"e_J": 1.0}}]})";
  }
  // a script that fails: the error says which and its exit status
  const std::string bad = (dir.path / "bad.py").string();
  {
    std::ofstream f(bad);
    f << "import sys\nsys.exit(3)\n";
  }
  ::setenv("MAGADCS_CAMPAIGN_REPORT_SCRIPT", bad.c_str(), 1);
  test::expect_error([&] { (void)write_campaign_report(campaign, (dir.path / "r").string()); },
                     {"campaign report script failed", "bad.py", "exit status 3"});
  ::unsetenv("MAGADCS_CAMPAIGN_REPORT_SCRIPT");
  // a report folder that cannot be made (a file in the way)
  { std::ofstream f(dir.path / "file"); }
  test::expect_error([&] { (void)write_campaign_report(campaign, (dir.path / "file" / "r").string()); },
                     {"file/r", "cannot create the report folder"});
}

TEST(CampaignReport, TheScriptRefusesMalformedStatisticsNamingTheFile) {
  MAGADCS_REQUIRE_PYTHON_STACK();
  const Folder dir;
  const std::string campaign = (dir.path / "campaign.json").string();
  {
    std::ofstream f(campaign);
    f << R"({"scenario": "s", "seed": 1, "runs": [{"index": 0, "figures": {"e_J": 1.0}}]})";
  }
  // the script itself (from the source tree) on a malformed statistics file: exit status 2 and the file named
  {
    std::ofstream f(dir.path / "statistics.json");
    f << R"({"figures": {"e_J": {"n": 1)";
  }
  int status = 0;
  const std::string out = test::run_command(py("tools/report/campaign_report.py") + " '" + campaign + "' '" +
                                                (dir.path / "statistics.json").string() + "' '" +
                                                (dir.path / "r2").string() + "' 2>&1",
                                            &status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << out;
  EXPECT_NE(out.find("statistics.json: malformed JSON"), std::string::npos) << out;
}

}  // namespace
}  // namespace magadcs::io
