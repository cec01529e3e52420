// The thesis's chapter 6, case by case, and the runs behind `magadcs run` and `magadcs reproduce`.
//
// Every case of sec. 6.2-6.6 on the HokieSat orbit and epoch of sec. 6.1.1, on the thesis's own
// field table (built-in thesis-b1, Appendix B), designed under either convention
// (control/design.hpp: physical, or thesis for the printed gains, thesis-errata item 6), with
// either reading of the printed initial rates (item 7): w_bo in deg/s, or w_bi in rad/s.
// A run designs the controller, checks it by Floquet, runs the averaged (LTI) and periodic (LTV)
// linear models and the nonlinear simulator, and classifies each response.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/design/design.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::reproduce {

enum class RateReading { w_bo_degps, w_bi_radps };
enum class Verdict { converges, oscillates, diverges };
std::string to_string(Verdict v);
std::string to_string(RateReading r);

struct ThesisCase {
  std::string id;        // e.g. "6.3.2-lqr-gg"
  std::string title;
  std::string section;   // "6.3.2"
  std::string figures;   // "6.5-6.9"
  Eigen::Vector3d inertia_kgm2;
  Quaternion q_bo0;
  Eigen::Vector3d w0_printed;  // the printed numbers, read per RateReading
  control::LawKind kind = control::LawKind::none;
  control::MomentLaw law = control::MomentLaw::mapping;
  Eigen::Matrix3d Kp = Eigen::Matrix3d::Zero(), Kd = Eigen::Matrix3d::Zero();
  control::Mat6 Q = control::Mat6::Identity();
  std::optional<control::Mat36> K_printed;  // the thesis's printed gain (eq. 6.7 ...)
  std::string K_equation;                   // "6.7"
  std::string thesis_verdict;               // what the thesis reports, in words
  std::optional<Verdict> thesis_linear;     // its verdicts where it states them
  std::optional<Verdict> thesis_nonlinear;
  std::optional<bool> thesis_floquet_stable;
  double duration_orbits = 20.0;
};

// The cases of chapter 6 in the thesis's order.
const std::vector<ThesisCase>& thesis_cases();
const ThesisCase& thesis_case(const std::string& id);  // Error naming the id if unknown

// The case's scenario (HokieSat orbit, thesis-b1 field at degree 10, dopri5 at rtol 1e-10).
sim::Scenario case_scenario(const ThesisCase& c, control::Conventions conv, RateReading reading);
control::DesignSpec case_spec(const ThesisCase& c, control::Conventions conv);

// converges: the pointing error over the last quarter of the run stays below both 1 deg and a
// tenth of its largest value over the first orbit; diverges: it exceeds twice that largest
// value or 90 deg (or the state stops being finite); oscillates otherwise.
Verdict classify(const sim::Result& r, double period_s);

struct RunOutcome {
  sim::Result result;
  Verdict verdict = Verdict::oscillates;
};

struct CaseRun {
  std::string id;     // case id / conventions / reading
  std::string title, section, figures;
  control::Conventions conventions = control::Conventions::physical;
  RateReading reading = RateReading::w_bo_degps;
  sim::Scenario scenario;
  control::DesignSpec spec;
  std::optional<control::Design> design;
  std::optional<control::Mat36> K_printed;
  std::string K_equation;
  std::string thesis_verdict;
  std::optional<Verdict> thesis_linear, thesis_nonlinear;
  std::optional<bool> thesis_floquet_stable;
  // the nonlinear run's law: the scenario's own (magadcs run), else the design's controller
  std::shared_ptr<const control::Controller> nonlinear_law;
  std::optional<RunOutcome> nonlinear, ltv, lti;
  bool agrees_with_thesis = true;
  std::string note;  // why it disagrees, where it does
};

struct RunOptions {
  bool nonlinear = true;
  bool ltv = true;
  bool lti = true;
  std::optional<double> duration_orbits;  // overrides the case's
};

CaseRun run_case(const ThesisCase& c, control::Conventions conv, RateReading reading, const RunOptions& opt = {});
// A user's scenario, as `magadcs run` does it.
CaseRun run_scenario(const assemble::LoadedScenario& ls, const RunOptions& opt = {});

// Writes DIR/cases.json and DIR/cases/<slug>/{nonlinear,ltv,lti}.csv and design.json for the
// runs (docs/report.md describes the layout), then DIR/report.html through the report script
// (tools/report/make_report.py, matplotlib). All into a fresh temporary folder beside DIR that
// is renamed to DIR at the end, so that a failure leaves no half-written report. Throws Error
// as check_output_folder.
// Throws Error unless DIR can be written: its nearest existing ancestor must be a writable
// folder and DIR itself, if it exists, a folder. Creates DIR's missing parent folders.
void check_output_folder(const std::string& dir);

// A run shown on its own after the cases, e.g. the long-period moment of figure 6.9.
struct ReportExtra {
  std::string key;    // e.g. "long_moment"
  std::string title;
  sim::Result result;
  double plot_from_s = 0.0;  // plot from this time on (e.g. after the initial transient)
};

void write_report(const std::string& dir, const std::vector<CaseRun>& runs, const std::string& title,
                  const std::string& command, const std::vector<ReportExtra>& extras = {});

// The built-in HokieSat scenario of `magadcs run` without a scenario file (sec. 6.1, 6.3.2).
const std::string& hokiesat_scenario_yaml();

}  // namespace magadcs::reproduce
