// magadcs simulate: run a scenario's nonlinear simulation and write its results.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::cli {

std::function<int()> add_simulate_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out = "out";
    std::string model = "nonlinear";
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("simulate", "Run the nonlinear simulation of a scenario file");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML; see docs/scenario.md)")->required();
  sub->add_option("-o,--output", a->out, "Output folder for history.csv and summary.json")
      ->capture_default_str();
  sub->add_option("--model", a->model,
                  "nonlinear (eq. 5.1-5.5), ltv (periodic linear, eq. 5.48) or linear (averaged, F - G-bar K)")
      ->check(CLI::IsMember({"nonlinear", "ltv", "linear"}))
      ->capture_default_str();
  sub->footer(
      "Writes OUT/history.csv (one row per output sample: quaternion q_bo, Euler 1-2-3 angles, rates,\n"
      "field in body and orbital frames, commanded and applied moment, torques, pointing error) and\n"
      "OUT/summary.json (final error, settling time, peak and RMS moment, energy, wall time), then\n"
      "prints the summary. The rows stream to OUT/history.csv.partial while the run goes (whole rows,\n"
      "so a killed run leaves the rows so far readable) and it becomes OUT/history.csv at the end.\n"
      "Numbers are in their shortest round-trip form. Exit status 2 when the scenario is invalid;\n"
      "nothing is written then.");
  return [a]() -> int {
    assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    io::ResultsWriter out(a->out, ls.scenario);  // checks the folder before the run, not after
    sim::Result r;
    if (a->model == "nonlinear") {
      r = sim::simulate(ls.scenario, *ls.controller, &out);  // rows stream to the folder
    } else {
      control::DesignSpec spec = ls.design;
      spec.floquet_check = false;
      const control::Design d = control::design(ls.scenario, spec);
      r = control::simulate_linear(ls.scenario, d,
                                   a->model == "ltv" ? control::LinearKind::ltv : control::LinearKind::lti);
      for (const sim::Sample& s : r.history) out.add(s);
    }
    out.finish(ls.scenario, r, ls.controller->name());
    std::cout << io::summary_json(ls.scenario, r, ls.controller->name()) << "\n";
    std::cerr << "wrote " << a->out << "/history.csv (" << out.rows() << " rows) and " << a->out
              << "/summary.json\n";
    return 0;
  };
}

}  // namespace magadcs::cli
