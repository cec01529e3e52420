// magadcs run / reproduce: the main job (design, Floquet, linear and nonlinear runs, report).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "magadcs/error.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/reproduce/thesis.hpp"

namespace magadcs::cli {
namespace {

std::string verdict_line(const reproduce::CaseRun& r) {
  std::ostringstream os;
  os << r.id << ": ";
  if (r.design) os << "spectral radius " << r.design->floquet.spectral_radius << ", ";
  if (r.ltv) os << "LTV " << reproduce::to_string(r.ltv->verdict) << ", ";
  if (r.nonlinear) {
    os << "nonlinear " << reproduce::to_string(r.nonlinear->verdict);
    const auto& s = r.nonlinear->result.summary;
    if (s.settling_time_s) os << " (settled at " << *s.settling_time_s / 3600.0 << " h)";
    os << ", peak moment " << s.peak_moment_norm_Am2 << " A m^2";
    if (r.design && !r.design->model.equilibrium().is_identity())
      os << "; equilibrium " << r.design->model.equilibrium().offset_rad * 180.0 / M_PI
         << " deg from the body axes, final error " << s.final_error_rad * 180.0 / M_PI << " deg from it, "
         << s.final_body_error_rad * 180.0 / M_PI << " deg of the body axes";
  }
  if (!r.thesis_verdict.empty()) os << (r.agrees_with_thesis ? "  [agrees with thesis]" : "  [DIFFERS: " + r.note + "]");
  return os.str();
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out = "magadcs-run";
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "run", "Design, Floquet-check, simulate (linear and nonlinear) a scenario and write a report");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML); without one, the HokieSat scenario of sec. 6.1");
  sub->add_option("-o,--output", a->out, "Output folder (report.html, cases.json, histories)")->capture_default_str();
  return [a]() -> int {
    assemble::LoadedScenario ls = a->scenario.empty()
                                ? assemble::parse_scenario(reproduce::hokiesat_scenario_yaml(), "(built-in hokiesat)")
                                : assemble::load_scenario(a->scenario);
    reproduce::check_output_folder(a->out);  // before the work, not after
    std::cerr << "run: " << ls.scenario.name << ": design, Floquet check, LTI, LTV and nonlinear runs...\n";
    const reproduce::CaseRun r = reproduce::run_scenario(ls);
    std::cerr << "run: " << verdict_line(r) << "\nrun: writing the report...\n";
    reproduce::write_report(a->out, {r}, "magadcs run: " + ls.scenario.name,
                            "magadcs run " + (a->scenario.empty() ? std::string() : a->scenario + " ") + "-o " + a->out);
    std::cout << "report: " << a->out << "/report.html\n";
    return 0;
  };
}

std::function<int()> add_reproduce_command(CLI::App& app) {
  struct Args {
    std::string out = "magadcs-reproduce";
    std::vector<std::string> cases;
    int jobs = 0;
    double orbits = 0.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "reproduce", "Every case of thesis chapter 6, under both conventions and both readings of its rates");
  sub->add_option("-o,--output", a->out, "Output folder (report.html, cases.json, histories)")->capture_default_str();
  sub->add_option("--case", a->cases, "Only these case ids (repeatable; default all)");
  sub->add_option("-j,--jobs", a->jobs, "Parallel runs (default: the number of cores)")->check(CLI::Range(0, 256));
  sub->add_option("--orbits", a->orbits, "Override every case's duration [orbits]")->check(CLI::Range(0.1, 1000.0));
  return [a]() -> int {
    reproduce::check_output_folder(a->out);
    std::vector<const reproduce::ThesisCase*> cases;
    if (a->cases.empty()) {
      for (const auto& c : reproduce::thesis_cases()) cases.push_back(&c);
    } else {
      for (const auto& id : a->cases) cases.push_back(&reproduce::thesis_case(id));
    }
    struct Job {
      const reproduce::ThesisCase* c;
      control::Conventions conv;
      reproduce::RateReading reading;
    };
    std::vector<Job> jobs;
    for (const auto* c : cases)
      for (auto conv : {control::Conventions::physical, control::Conventions::thesis})
        for (auto rd : {reproduce::RateReading::w_bo_degps, reproduce::RateReading::w_bi_radps})
          jobs.push_back({c, conv, rd});
    reproduce::RunOptions opt;
    if (a->orbits > 0) opt.duration_orbits = a->orbits;
    std::vector<std::optional<reproduce::CaseRun>> results(jobs.size());
    std::vector<std::string> errors(jobs.size());
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex io;
    const unsigned n_threads =
        a->jobs > 0 ? static_cast<unsigned>(a->jobs) : std::max(1u, std::thread::hardware_concurrency());
    auto worker = [&]() {
      for (std::size_t k; (k = next++) < jobs.size();) {
        try {
          results[k] = reproduce::run_case(*jobs[k].c, jobs[k].conv, jobs[k].reading, opt);
        } catch (const Error& e) {
          errors[k] = e.what();
        }
        const std::size_t d = ++done;
        std::lock_guard<std::mutex> lock(io);
        std::cerr << "reproduce: [" << d << "/" << jobs.size() << "] "
                  << (results[k] ? verdict_line(*results[k]) : jobs[k].c->id + ": error: " + errors[k]) << "\n";
      }
    };
    std::vector<std::thread> pool;
    for (unsigned i = 0; i < std::min<unsigned>(n_threads, static_cast<unsigned>(jobs.size())); ++i)
      pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    std::vector<reproduce::CaseRun> runs;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (!results[k]) throw Error(jobs[k].c->id + ": " + errors[k]);
      runs.push_back(std::move(*results[k]));
    }
    // figure 6.9: the moment of the gravity-gradient LQR (sec. 6.3.2) over 7 days
    std::vector<reproduce::ReportExtra> extras;
    if (a->cases.empty() && a->orbits == 0.0) {
      std::cerr << "reproduce: the long-period moment of figure 6.9 (6.3.2 LQR, 7 days; 25 days sampled once per "
                   "orbit)...\n";
      const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
      sim::Scenario sc = reproduce::case_scenario(c, control::Conventions::physical, reproduce::RateReading::w_bo_degps);
      control::DesignSpec spec = reproduce::case_spec(c, control::Conventions::physical);
      spec.floquet_check = false;
      const control::Design d = control::design(sc, spec);
      const auto moment_run = [&](double days, double output_step_s) {
        sc.duration_s = days * 86400.0;
        sc.output_step_s = output_step_s;
        return sim::simulate(sc, *control::make_controller(spec, d));
      };
      extras.push_back({"long_moment", "Figure 6.9: moment of the gravity-gradient LQR (sec. 6.3.2) over 7 days",
                        moment_run(7.0, 120.0)});
      // errata 9: the six-day envelope of figure 6.9 appears when the curve is sampled about
      // once per orbit (docs/thesis.md)
      const double T = d.model.period_s();
      extras.push_back({"long_moment_sampled", "Errata 9: the same, sampled every T + 30 s, days 1-25",
                        moment_run(25.0, T + 30.0), 86400.0});
    }
    std::cerr << "reproduce: writing the report...\n";
    reproduce::write_report(a->out, runs, "magadcs reproduce: thesis chapter 6", "magadcs reproduce -o " + a->out,
                            extras);
    int agree = 0, compared = 0;
    for (const auto& r : runs) {
      if (r.thesis_verdict.empty()) continue;
      ++compared;
      agree += r.agrees_with_thesis ? 1 : 0;
    }
    std::cout << runs.size() << " runs, " << agree << " of " << compared << " agree with the thesis's verdicts\n"
              << "report: " << a->out << "/report.html\n";
    return 0;
  };
}

}  // namespace magadcs::cli
