// Subcommands of the magadcs command-line tool. Each registers itself on the CLI11 app and
// returns the process exit status when run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace magadcs::cli {

// Registers `field`; the returned function runs it after parsing.
std::function<int()> add_field_command(CLI::App& app);
// Registers `simulate`.
std::function<int()> add_simulate_command(CLI::App& app);
// Registers `design`, `floquet` and `optimize` (thesis ch. 5).
std::function<int()> add_design_command(CLI::App& app);
std::function<int()> add_floquet_command(CLI::App& app);
std::function<int()> add_optimize_command(CLI::App& app);
// magadcs tune SCENARIO --requirements REQ.yaml -o OUT.yaml: Q or P-D gains under requirements
std::function<int()> add_tune_command(CLI::App& app);
// Registers `robustness` (the nonlinear capture angle, sec. 7.3).
std::function<int()> add_robustness_command(CLI::App& app);
// Registers `run` and `reproduce` (the main job and thesis chapter 6, with the report).
std::function<int()> add_run_command(CLI::App& app);
std::function<int()> add_reproduce_command(CLI::App& app);
// Registers `coil` (torque-coil sizing, thesis Appendix A).
std::function<int()> add_coil_command(CLI::App& app);
// Registers `analyze` (gg-stability, slew, pitch-field).
std::function<int()> add_analyze_command(CLI::App& app);
// Registers `campaign` (Monte Carlo campaigns: run, resume, rerun, export).
std::function<int()> add_campaign_command(CLI::App& app);

}  // namespace magadcs::cli
