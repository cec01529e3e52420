// The cases of thesis chapter 6 and the runs of `magadcs run` / `magadcs reproduce`.
#include "magadcs/reproduce/thesis.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <utility>

#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/io/json_matrix.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/version.hpp"

namespace magadcs::builtin_text {
extern const char* const kMakeReportPy;  // tools/report/make_report.py (cmake/embed_text.cmake)
}  // namespace magadcs::builtin_text

namespace magadcs::reproduce {
namespace {

constexpr double kDeg = M_PI / 180.0;
using control::Mat36;
using control::Mat6;

Mat6 diag6(std::initializer_list<double> d) {
  control::Vec6 v;
  int i = 0;
  for (double x : d) v[i++] = x;
  return v.asDiagonal();
}

Mat36 rows(std::initializer_list<double> k) {
  Mat36 K;
  int i = 0;
  for (double x : k) {
    K(i / 6, i % 6) = x;
    ++i;
  }
  return K;
}

const Eigen::Vector3d kGG(1.0, 1.4, 0.6);     // eq. 6.2
const Eigen::Vector3d kNonGG(1.1, 1.0, 1.2);  // eq. 6.3, 6.24
const Eigen::Vector3d kI618(1.0, 0.6, 1.4);   // eq. 6.18
const Quaternion kQ14(0.04963, 0.11436, 0.00138, 0.99220);  // eq. 6.1
const Eigen::Vector3d kW14(3.1540e-3, 6.9167e-3, 1.2041e-3);
const Quaternion kQ6(0.01990, 0.04584, 0.00550, 0.99875);  // eq. 6.4
const Eigen::Vector3d kW6(3.306e-3, 6.851e-3, 1.171e-3);

std::vector<ThesisCase> make_cases() {
  std::vector<ThesisCase> v;
  auto base = [&](std::string id, std::string title, std::string sec, std::string figs, Eigen::Vector3d I) {
    ThesisCase c;
    c.id = std::move(id);
    c.title = std::move(title);
    c.section = std::move(sec);
    c.figures = std::move(figs);
    c.inertia_kgm2 = I;
    c.q_bo0 = kQ14;
    c.w0_printed = kW14;
    return c;
  };
  const Mat6 q1 = diag6({1e-3, 1e-3, 1e-3, 1, 1, 1});
  {
    ThesisCase c = base("6.2-none-14deg", "No control, initial error 14 deg", "6.2", "6.1", kGG);
    c.thesis_verdict = "linear and nonlinear agree early and drift apart later; no damping";
    c.thesis_linear = c.thesis_nonlinear = Verdict::oscillates;
    c.duration_orbits = 10;
    v.push_back(c);
    c = base("6.2-none-6deg", "No control, initial error 6 deg", "6.2", "6.2", kGG);
    c.q_bo0 = kQ6;
    c.w0_printed = kW6;
    c.thesis_verdict = "closer agreement of linear and nonlinear than at 14 deg; no damping";
    c.thesis_linear = c.thesis_nonlinear = Verdict::oscillates;
    c.duration_orbits = 10;
    v.push_back(c);
  }
  {
    // eq. 5.40 makes the P-D output the magnetic torque g_m itself: the projection of sec. 4.1.3
    ThesisCase c = base("6.3.1-pd-gg", "P-D, gravity-gradient stable", "6.3.1", "6.3-6.4", kGG);
    c.kind = control::LawKind::pd;
    c.law = control::MomentLaw::projection;
    c.Kp = 1e-4 * Eigen::Matrix3d::Identity();  // eq. 6.5
    c.Kd = 5e-3 * Eigen::Matrix3d::Identity();
    c.thesis_verdict = "linear and nonlinear converge";
    c.thesis_linear = c.thesis_nonlinear = Verdict::converges;
    v.push_back(c);
    c.id = "6.4.1-pd-non-gg";
    c.title = "P-D, not gravity-gradient stable";
    c.section = "6.4.1";
    c.figures = "6.10-6.11";
    c.inertia_kgm2 = kNonGG;
    c.thesis_verdict = "linear converges, nonlinear does not stabilise";
    c.thesis_linear = Verdict::converges;
    c.thesis_nonlinear = Verdict::diverges;
    v.push_back(c);
  }
  auto lqr = [&](std::string id, std::string title, std::string sec, std::string figs, Eigen::Vector3d I, Mat6 Q,
                 std::optional<Mat36> K, std::string keq) {
    ThesisCase c = base(std::move(id), std::move(title), std::move(sec), std::move(figs), I);
    c.kind = control::LawKind::lqr;
    c.Q = Q;
    c.K_printed = K;
    c.K_equation = std::move(keq);
    return c;
  };
  {
    ThesisCase c = lqr("6.3.2-lqr-gg", "LQR, gravity-gradient stable", "6.3.2", "6.5-6.9", kGG, q1,
                       rows({0.0014, 0, -0.0038, 16.1206, -0.1190, -1.1532, -0.0001, 0.0051, 0, -0.0688, 29.7242,
                             -0.0501, 0.0121, 0, 0.0056, -0.7335, 0.0334, 32.8568}),
                       "6.7");
    c.thesis_verdict = "multipliers inside the unit circle; linear and nonlinear converge";
    c.thesis_floquet_stable = true;
    c.thesis_linear = c.thesis_nonlinear = Verdict::converges;
    v.push_back(c);
  }
  {
    ThesisCase c = lqr("6.4.2-lqr-case1", "LQR case 1, not gravity-gradient stable", "6.4.2", "6.12-6.14", kNonGG,
                       diag6({1e-2, 1e-2, 1e-2, 1, 1, 1}),
                       rows({0.1272, 0.0001, -0.0916, 154.2954, 0.1902, -22.4310, 0.0006, 0.1268, 0.0001, 0.2020,
                             125.3893, 0.7256, 0.1110, 0, 0.0668, -8.7619, 0.1873, 146.5544}),
                       "6.9");
    c.thesis_verdict = "linear and nonlinear converge";
    c.thesis_linear = c.thesis_nonlinear = Verdict::converges;
    v.push_back(c);
    // eq. 6.11 as printed; its K(1,6) = 0.7348 is a copy of K(2,6) (thesis-errata item 5)
    c = lqr("6.4.2-lqr-case2", "LQR case 2, not gravity-gradient stable", "6.4.2", "6.15-6.16", kNonGG, q1,
            rows({0.0605, 0, -0.0377, 90.2200, 0.0687, 0.7348, 0.0007, 0.0636, 0, 0.1110, 88.8296, 0.7348, 0.0785,
                  0.0001, 0.0157, 2.4290, 0.2100, 87.1211}),
            "6.11");
    c.thesis_verdict = "linear converges; nonlinear oscillates about the target without damping";
    c.thesis_linear = Verdict::converges;
    c.thesis_nonlinear = Verdict::oscillates;
    v.push_back(c);
  }
  {
    ThesisCase c = lqr("6.5.1-opt-gg", "Optimised Q (Nelder-Mead), gravity-gradient stable", "6.5.1", "6.17-6.19",
                       kGG, diag6({0.0131, 0.0065, 0.0062, 0.2206, 9.047, 2.9558}),
                       rows({0.0209, 0, -0.0085, 55.7854, -0.1676, -3.4864, -0.0004, 0.0294, -0.0001, -0.1466,
                             71.5140, -0.0617, 0.0223, 0, 0.0305, -2.3105, 0.1207, 77.1279}),
                       "6.14");
    c.thesis_verdict = "damps faster than Q1 (eq. 6.12) in linear and nonlinear, with more moment";
    c.thesis_linear = c.thesis_nonlinear = Verdict::converges;
    v.push_back(c);
    c = lqr("6.5.2-opt-non-gg", "Optimised Q (Nelder-Mead), not gravity-gradient stable", "6.5.2", "6.20-6.23",
            kNonGG, diag6({0.0062, 0.0042, 0.0108, 0.9929, 3.9543, 0.7642}),
            rows({0.1149, 0.0001, -0.0973, 151.3005, 0.1872, -27.7954, 0.0006, 0.0930, 0.0001, 0.1293, 107.4339,
                  0.7625, 0.0985, 0.0001, 0.0636, -10.8590, 0.2085, 137.1822}),
            "6.17");
    c.thesis_verdict = "linear damps faster than cases 1 and 2; nonlinear converges, unlike case 2";
    c.thesis_linear = c.thesis_nonlinear = Verdict::converges;
    v.push_back(c);
  }
  {
    ThesisCase c = lqr("6.5.2-I618-Q1", "Inertia diag(1, 0.6, 1.4), Q1 = identity", "6.5.2", "(text)", kI618,
                       Mat6::Identity(), std::nullopt, "");
    c.thesis_verdict = "multipliers outside the unit circle; linear and nonlinear unstable";
    c.thesis_floquet_stable = false;
    c.thesis_linear = c.thesis_nonlinear = Verdict::diverges;
    v.push_back(c);
    c = lqr("6.5.2-I618-Q2", "Inertia diag(1, 0.6, 1.4), Nelder-Mead Q2", "6.5.2", "6.24", kI618,
            diag6({0.0327, 1.7620, 1.1213, 1.5065, 0.8573, 1.1942}),
            rows({0.5392, -0.0030, -0.7248, 346.2718, -0.1119, -243.0317, 0.0026, 1.4267, 0.0001, 1.0490, 325.7985,
                  0.7905, 0.2346, -0.0026, 0.8619, -73.5638, -0.2331, 520.8340}),
            "6.21");
    c.thesis_verdict = "linear stable; nonlinear unstable, does not converge";
    c.thesis_linear = Verdict::converges;
    c.thesis_nonlinear = Verdict::diverges;
    v.push_back(c);
    c = lqr("6.5.2-I618-Q3", "Inertia diag(1, 0.6, 1.4), eigenvector-method Q3", "6.5.2", "6.25", kI618,
            diag6({0.1, 1000, 0.005, 1, 1, 1}),
            rows({0.5, -0.1, -0.1, 261.3, -5.1, 42.1, 0, 31.7, 0, 1.1, 1536.2, 0.7, 0.3, -0.1, 0.2, 12.6, -2.3, 285.5}),
            "6.23");
    c.thesis_verdict = "multipliers inside the unit circle; nonlinear converges (extended view)";
    c.thesis_floquet_stable = true;
    c.thesis_nonlinear = Verdict::converges;
    c.duration_orbits = 40;
    v.push_back(c);
  }
  {
    // eq. 6.28 is printed identical to eq. 6.9 although Q differs (thesis-errata item 5)
    ThesisCase c = lqr("6.6-inverted", "Inverted spacecraft (179 deg)", "6.6", "6.26-6.27", kNonGG,
                       diag6({0.01, 0.01, 0.01, 10, 10, 10}),
                       rows({0.1272, 0.0001, -0.0916, 154.2954, 0.1902, -22.4310, 0.0006, 0.1268, 0.0001, 0.2020,
                             125.3893, 0.7256, 0.1110, 0, 0.0668, -8.7619, 0.1873, 146.5544}),
                       "6.28");
    c.q_bo0 = Quaternion(0.9999, 0.0, 0.0, 0.0087);  // eq. 6.25
    c.w0_printed = Eigen::Vector3d(0.0, 1.135e-3, 0.020e-3);  // eq. 6.26
    c.thesis_verdict = "the nonlinear controller recovers the inverted spacecraft";
    c.thesis_nonlinear = Verdict::converges;
    c.duration_orbits = 30;
    v.push_back(c);
  }
  return v;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char ch : s) o += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-') ? ch : '_';
  return o;
}

}  // namespace

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::converges:
      return "converges";
    case Verdict::oscillates:
      return "oscillates";
    case Verdict::diverges:
      return "diverges";
  }
  return "?";
}
std::string to_string(RateReading r) { return r == RateReading::w_bo_degps ? "w_bo_degps" : "w_bi_radps"; }

const std::vector<ThesisCase>& thesis_cases() {
  static const std::vector<ThesisCase> cases = make_cases();
  return cases;
}

const ThesisCase& thesis_case(const std::string& id) {
  for (const auto& c : thesis_cases())
    if (c.id == id) return c;
  std::string list;
  for (const auto& c : thesis_cases()) list += (list.empty() ? "" : ", ") + c.id;
  throw Error("unknown thesis case '" + id + "' (cases: " + list + ")");
}

sim::Scenario case_scenario(const ThesisCase& c, control::Conventions conv, RateReading reading) {
  sim::Scenario sc;
  sc.name = c.id;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");  // sec. 6.1.1
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.spacecraft.inertia = Inertia::diagonal(c.inertia_kgm2.x(), c.inertia_kgm2.y(), c.inertia_kgm2.z());
  sc.q_bo0 = c.q_bo0.normalized();
  if (reading == RateReading::w_bo_degps) {
    sc.w0_radps = c.w0_printed * kDeg;
    sc.w0_frame = sim::RateFrame::body_orbit;
  } else {
    sc.w0_radps = c.w0_printed;
    sc.w0_frame = sim::RateFrame::body_inertial;
  }
  sc.integrator.method = sim::Integrator::dopri5;
  sc.integrator.rtol = 1e-10;
  sc.integrator.atol = 1e-12;
  sc.duration_s = c.duration_orbits * orbit::period_s(6764.44e3);
  sc.output_step_s = 60.0;
  sc.settling.angle_rad = 1.0 * kDeg;
  sc.settling.hold_s = orbit::period_s(6764.44e3);
  return conv == control::Conventions::thesis ? control::apply_thesis_conventions(sc) : sc;
}

control::DesignSpec case_spec(const ThesisCase& c, control::Conventions conv) {
  control::DesignSpec s;
  s.kind = c.kind;
  s.law = c.law;
  s.conventions = conv;
  s.Kp = c.Kp;
  s.Kd = c.Kd;
  s.Q = c.Q;
  return s;
}

Verdict classify(const sim::Result& r, double period_s) {
  const auto& h = r.history;
  if (h.empty()) return Verdict::diverges;
  double early = 0.0, late = 0.0;
  const double t_end = h.back().t_s;
  for (const auto& s : h) {
    const double e = s.pointing_error_rad;
    if (!std::isfinite(e) || !s.w_bo_radps.allFinite()) return Verdict::diverges;
    if (s.t_s <= period_s) early = std::max(early, e);
    if (s.t_s >= 0.75 * t_end) late = std::max(late, e);
  }
  if (late > 2.0 * early || late > 90.0 * kDeg) return Verdict::diverges;
  if (late < 1.0 * kDeg && late < 0.1 * early) return Verdict::converges;
  return Verdict::oscillates;
}

namespace {

void judge(CaseRun& run) {
  std::ostringstream note;
  bool ok = true;
  auto cmp = [&](const char* what, const std::optional<Verdict>& thesis, const std::optional<RunOutcome>& ours) {
    if (!thesis || !ours) return;
    if (*thesis != ours->verdict) {
      ok = false;
      note << what << ": thesis " << to_string(*thesis) << ", magadcs " << to_string(ours->verdict) << ". ";
    }
  };
  cmp("linear (LTV)", run.thesis_linear, run.ltv);
  cmp("nonlinear", run.thesis_nonlinear, run.nonlinear);
  if (run.thesis_floquet_stable && run.design && *run.thesis_floquet_stable != run.design->floquet.stable) {
    ok = false;
    note << "Floquet: thesis " << (*run.thesis_floquet_stable ? "stable" : "unstable") << ", magadcs "
         << (run.design->floquet.stable ? "stable" : "unstable") << " (spectral radius "
         << run.design->floquet.spectral_radius << "). ";
  }
  run.agrees_with_thesis = ok;
  run.note = note.str();
}

CaseRun run_common(CaseRun run, const RunOptions& opt) {
  const double T = orbit::period_s(run.scenario.orbit0, run.scenario.mu);
  if (opt.duration_orbits) run.scenario.duration_s = *opt.duration_orbits * T;
  run.design = control::design(run.scenario, run.spec);
  if (opt.nonlinear) {
    RunOutcome o{run.nonlinear_law ? sim::simulate(run.scenario, *run.nonlinear_law)
                                   : sim::simulate(run.scenario, *control::make_controller(run.spec, *run.design)),
                 {}};
    o.verdict = classify(o.result, T);
    run.nonlinear = std::move(o);
  }
  if (opt.ltv) {
    RunOutcome o{control::simulate_linear(run.scenario, *run.design, control::LinearKind::ltv), {}};
    o.verdict = classify(o.result, T);
    run.ltv = std::move(o);
  }
  if (opt.lti) {
    RunOutcome o{control::simulate_linear(run.scenario, *run.design, control::LinearKind::lti), {}};
    o.verdict = classify(o.result, T);
    run.lti = std::move(o);
  }
  judge(run);
  return run;
}

}  // namespace

CaseRun run_case(const ThesisCase& c, control::Conventions conv, RateReading reading, const RunOptions& opt) {
  CaseRun run;
  run.id = c.id + "/" + (conv == control::Conventions::thesis ? "thesis" : "physical") + "/" + to_string(reading);
  run.title = c.title;
  run.section = c.section;
  run.figures = c.figures;
  run.conventions = conv;
  run.reading = reading;
  run.scenario = case_scenario(c, conv, reading);
  run.spec = case_spec(c, conv);
  run.K_printed = c.K_printed;
  run.K_equation = c.K_equation;
  run.thesis_verdict = c.thesis_verdict;
  run.thesis_linear = c.thesis_linear;
  run.thesis_nonlinear = c.thesis_nonlinear;
  run.thesis_floquet_stable = c.thesis_floquet_stable;
  return run_common(std::move(run), opt);
}

CaseRun run_scenario(const assemble::LoadedScenario& ls, const RunOptions& opt) {
  io::check_scenario_name(ls.scenario.name);  // it names the case's folder of the report
  CaseRun run;
  run.id = ls.scenario.name;
  run.title = ls.scenario.name + ", from " + ls.source;
  run.conventions = ls.design.conventions;
  run.reading = ls.scenario.w0_frame == sim::RateFrame::body_orbit ? RateReading::w_bo_degps : RateReading::w_bi_radps;
  run.scenario = ls.scenario;
  run.spec = ls.design;
  // the scenario's own law (the loader made it from the same design: for a mode manager or
  // B-dot the design's controller would be another law)
  if (ls.controller) run.nonlinear_law = ls.controller->clone();
  return run_common(std::move(run), opt);
}

namespace {

using nlohmann::json;


std::string mode_name(const sim::Summary& s, int m) {
  return m >= 0 && static_cast<std::size_t>(m) < s.modes.size() ? s.modes[static_cast<std::size_t>(m)] : std::to_string(m);
}
json mode_changes_json(const sim::Summary& s) {
  json a = json::array();
  for (const sim::ModeChange& c : s.mode_changes)
    a.push_back({{"t_s", c.t_s}, {"from", mode_name(s, c.from)}, {"to", mode_name(s, c.to)}});
  return a;
}
json time_in_mode_json(const sim::Summary& s) {
  json o = json::object();
  for (std::size_t i = 0; i < s.time_in_mode_s.size() && i < s.modes.size(); ++i) o[s.modes[i]] = s.time_in_mode_s[i];
  return o;
}

json summary_of(const sim::Result& r) {
  const sim::Summary& s = r.summary;
  return {{"final_error_deg", s.final_error_rad / kDeg},
          {"settling_time_s", s.settling_time_s ? json(*s.settling_time_s) : json(nullptr)},
          {"peak_moment_Am2", s.peak_moment_norm_Am2},
          {"rms_moment_Am2", s.rms_moment_norm_Am2},
          {"wall_time_s", s.wall_time_s},
          {"modes", s.modes},
          {"mode_changes", mode_changes_json(s)},
          {"time_in_mode_s", time_in_mode_json(s)},
          {"detumble_time_s", s.detumble_time_s ? json(*s.detumble_time_s) : json(nullptr)},
          {"coil_energy_J", s.coil_energy_J},
          {"mean_coil_power_W", s.mean_coil_power_W},
          {"peak_coil_power_W", s.peak_coil_power_W}};
}

void write_csv(const std::filesystem::path& p, const sim::Result& r) {
  std::ofstream f(p);
  if (!f) throw Error(p.string() + ": cannot write");
  io::write_history_csv(f, r);
  if (!f) throw Error(p.string() + ": write failed");
}

// The report script: MAGADCS_REPORT_SCRIPT names one to run instead (a developer editing it);
// otherwise the copy compiled into the library (tools/report/make_report.py, see
// cmake/embed_text.cmake) is written into the working folder `dir`, so nothing is read from
// the source tree at run time. Returns the script's path and whether it is the built-in copy.
std::pair<std::filesystem::path, bool> report_script(const std::filesystem::path& dir) {
  if (const char* e = std::getenv("MAGADCS_REPORT_SCRIPT"); e != nullptr && *e != '\0') return {e, false};
  const std::filesystem::path p = dir / "make_report.py";
  std::ofstream f(p);
  f << builtin_text::kMakeReportPy;
  f.close();
  if (!f) throw Error(p.string() + ": cannot write the report script");
  return {p, true};
}

}  // namespace

void check_output_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw Error("output folder: empty name");
  const fs::path out = fs::absolute(fs::path(dir)).lexically_normal();
  fs::path parent = out.parent_path();
  // the nearest existing ancestor must be a writable folder (missing folders are created)
  fs::path p = parent;
  while (!p.empty() && !fs::exists(p)) p = p.parent_path();
  if (!fs::is_directory(p)) throw Error(dir + ": " + p.string() + " is not a folder");
  if (::access(p.c_str(), W_OK) != 0) throw Error(dir + ": the folder " + p.string() + " is not writable");
  if (fs::exists(out) && !fs::is_directory(out)) throw Error(dir + ": exists and is not a folder");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error(dir + ": cannot create " + parent.string() + ": " + ec.message());
}

namespace {
// Runs argv[0] with the arguments, waits, and returns its exit status (-1 if it could not be
// started or did not exit normally, e.g. killed by a signal).
int run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

void write_report(const std::string& dir, const std::vector<CaseRun>& runs, const std::string& title,
                  const std::string& command, const std::vector<ReportExtra>& extras) {
  namespace fs = std::filesystem;
  check_output_folder(dir);
  const fs::path out = fs::absolute(fs::path(dir)).lexically_normal();
  const fs::path parent = out.parent_path();
  std::mt19937_64 rng(static_cast<unsigned long>(std::chrono::steady_clock::now().time_since_epoch().count()));
  const fs::path tmp = parent / (out.filename().string() + ".tmp-" + std::to_string(rng() % 1000000000));
  fs::create_directory(tmp);
  try {
    json cases = json::array();
    for (const CaseRun& r : runs) {
      const std::string s = slug(r.id);
      fs::create_directories(tmp / "cases" / s);
      json c;
      c["id"] = r.id;
      c["title"] = r.title;
      c["section"] = r.section;
      c["figures"] = r.figures;
      c["conventions"] = r.conventions == control::Conventions::thesis ? "thesis" : "physical";
      c["rate_reading"] = to_string(r.reading);
      c["controller"] = r.spec.kind == control::LawKind::none  ? "none"
                        : r.spec.kind == control::LawKind::pd  ? "pd"
                        : r.spec.kind == control::LawKind::lqr ? "lqr"
                                                               : "periodic_lqr";
      if ((r.spec.kind == control::LawKind::lqr || r.spec.kind == control::LawKind::periodic_lqr) && !r.spec.K) {
        json q = json::array();
        for (int i = 0; i < 6; ++i) q.push_back(r.spec.Q(i, i));  // (diagonal() is strided: no .data())
        c["Q_diag"] = q;
      } else {
        c["Q_diag"] = nullptr;
      }
      c["K_equation"] = r.K_equation;
      c["orbit_period_s"] = orbit::period_s(r.scenario.orbit0, r.scenario.mu);
      if (r.design) {
        const control::Design& d = *r.design;
        c["K"] = io::matrix_json(d.K);
        json mult = json::array(), lti = json::array();
        for (int i = 0; i < 6; ++i) {
          mult.push_back({{"re", d.floquet.multipliers[i].real()},
                          {"im", d.floquet.multipliers[i].imag()},
                          {"abs", std::abs(d.floquet.multipliers[i])}});
          lti.push_back({{"re", d.lti_eigenvalues[i].real()}, {"im", d.lti_eigenvalues[i].imag()}});
        }
        c["multipliers"] = mult;
        c["lti_eigenvalues"] = lti;
        c["spectral_radius"] = d.floquet.spectral_radius;
        c["floquet_stable"] = d.floquet.stable;
        if (r.K_printed) {
          c["K_printed"] = io::matrix_json(*r.K_printed);
          json rel = json::array();
          for (int i = 0; i < 3; ++i) {
            json row = json::array();
            for (int j = 0; j < 6; ++j) {
              const double p = (*r.K_printed)(i, j);
              row.push_back(std::abs(p) > 0.05 ? json((d.K(i, j) - p) / std::abs(p)) : json(nullptr));
            }
            rel.push_back(row);
          }
          c["K_rel_diff"] = rel;
        } else {
          c["K_printed"] = nullptr;
          c["K_rel_diff"] = nullptr;
        }
        std::ofstream dj(tmp / "cases" / s / "design.json");
        dj << json({{"F", io::matrix_json(d.model.F())},
                    {"G_bar", io::matrix_json(d.model.G_bar())},
                    {"G_bar_error", d.model.G_bar_error()},
                    {"K", io::matrix_json(d.K)},
                    {"K_quaternion", io::matrix_json(d.K_quaternion)},
                    {"riccati_residual_rel", d.care ? json(d.care->residual_rel) : json(nullptr)},
                    {"liouville_rel_error", d.floquet.liouville_rel_error}})
                  .dump(2);
      }
      c["thesis_verdict"] = r.thesis_verdict;
      json verdict = json::object();
      json run_files = json::object();
      auto add = [&](const char* name, const std::optional<RunOutcome>& o) {
        if (!o) return;
        verdict[name] = to_string(o->verdict);
        const std::string rel = "cases/" + s + "/" + name + ".csv";
        write_csv(tmp / rel, o->result);
        run_files[name] = {{"history", rel}, {"summary", summary_of(o->result)}};
      };
      add("nonlinear", r.nonlinear);
      add("ltv", r.ltv);
      add("lti", r.lti);
      c["verdict"] = verdict;
      c["runs"] = run_files;
      c["agrees_with_thesis"] = r.agrees_with_thesis;
      c["note"] = r.note;
      cases.push_back(c);
    }
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    json extra = json::object();
    for (const ReportExtra& e : extras) {
      const std::string rel = "cases/extra_" + slug(e.key) + ".csv";
      fs::create_directories(tmp / "cases");
      write_csv(tmp / rel, e.result);
      extra[e.key] = {{"history", rel}, {"title", e.title}, {"summary", summary_of(e.result)}, {"orbit_period_s", nullptr}};
      if (e.plot_from_s > 0.0) extra[e.key]["from_s"] = e.plot_from_s;
    }
    json doc = {{"title", title},
                {"generated", when},
                {"magadcs_version", kVersion},
                {"command", command},
                {"cases", cases}};
    if (!extras.empty()) doc["extra"] = extra;
    {
      std::ofstream f(tmp / "cases.json");
      f << doc.dump(1) << "\n";
      if (!f) throw Error((tmp / "cases.json").string() + ": write failed");
    }
    // the script by posix_spawn with its arguments as they are (a title or path with quotes or
    // spaces reaches it unchanged; no shell)
    const auto [script, builtin] = report_script(tmp);
    const int rc = run_process({"/usr/bin/python3", script.string(), tmp.string(), "--title", title});
    if (rc != 0 || !fs::exists(tmp / "report.html"))
      throw Error("the report script failed (" + (builtin ? std::string("built-in make_report.py") : script.string()) +
                  ", exit status " + std::to_string(rc) + ")");
    if (builtin) fs::remove(script);
    // replace DIR in one rename (an existing DIR is moved aside first and removed after)
    fs::path old;
    if (fs::exists(out)) {
      old = parent / (out.filename().string() + ".old-" + std::to_string(rng() % 1000000000));
      fs::rename(out, old);
    }
    fs::rename(tmp, out);
    if (!old.empty()) fs::remove_all(old);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

const std::string& hokiesat_scenario_yaml() {
  static const std::string y = R"(# HokieSat (thesis sec. 6.1): constant-coefficient LQR of the gravity-gradient-stable body
name: hokiesat
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1, 1.4, 0.6]
  max_moment_Am2: 0.9
attitude:
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping
  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]
  R: [1, 1, 1]
integrator: {method: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 20
output_step_s: 60
settling: {angle_deg: 1.0, hold_s: 5400}
)";
  return y;
}

}  // namespace magadcs::reproduce
