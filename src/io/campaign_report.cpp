// The campaign's report (io/campaign_report.hpp): statistics.json, then the embedded script.
#include "magadcs/io/campaign_report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "magadcs/error.hpp"

namespace magadcs::builtin_text {
extern const char* const kCampaignReportPy;  // tools/report/campaign_report.py (cmake/embed_text.cmake)
}  // namespace magadcs::builtin_text

namespace magadcs::io {
namespace {

namespace fs = std::filesystem;

// Runs args[0] with the arguments (no shell: paths with spaces or quotes arrive as they are),
// its standard output discarded, its standard error the caller's; returns its exit status, -1
// where it could not start or did not exit (a signal).
int run_quietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (started != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A folder of our own under the system's temporary folder, removed with this object.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "magadcs-campaign-report-XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw Error(t + ": cannot create a temporary folder");
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// text into path, whole or not at all (a temporary file beside it, renamed)
void write_whole(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot write: " + ec.message());
}

}  // namespace

CampaignReportFiles write_campaign_report(const std::string& campaign_json, const std::string& out_dir,
                                          const CampaignReportOptions& options) {
  const CampaignTable table = load_campaign_json(campaign_json);
  CampaignStatisticsOptions so = options.statistics;
  so.campaign_dir = options.campaign_dir
                        ? *options.campaign_dir
                        : fs::absolute(campaign_json).parent_path().lexically_normal().string();
  const std::string stats = campaign_statistics_json(table, so).dump(1) + "\n";
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw Error(out_dir + ": cannot create the report folder" + (ec ? ": " + ec.message() : ""));
  CampaignReportFiles files{(fs::path(out_dir) / "statistics.json").string(),
                            (fs::path(out_dir) / "campaign_report.html").string()};
  write_whole(files.statistics_json, stats);

  const TempDir tmp;
  std::string script;
  bool builtin = true;
  if (const char* e = std::getenv("MAGADCS_CAMPAIGN_REPORT_SCRIPT"); e != nullptr && *e != '\0') {
    script = e;
    builtin = false;
  } else {
    script = (tmp.path / "campaign_report.py").string();
    std::ofstream f(script);
    f << builtin_text::kCampaignReportPy;
    f.close();
    if (!f) throw Error(script + ": cannot write the report script");
  }
  std::vector<std::string> args = {"/usr/bin/python3", script, campaign_json, files.statistics_json, out_dir};
  if (!options.title.empty()) {
    args.push_back("--title");
    args.push_back(options.title);
  }
  const int rc = run_quietly(args);
  if (rc != 0 || !fs::exists(files.html))
    throw Error("the campaign report script failed (" +
                (builtin ? std::string("built-in campaign_report.py") : script) + ", exit status " +
                std::to_string(rc) + (rc == -1 ? ": /usr/bin/python3 could not run it" : "") + ")");
  return files;
}

}  // namespace magadcs::io
