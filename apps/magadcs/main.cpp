// magadcs: the command line. The only place that catches magadcs::Error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "magadcs/error.hpp"
#include "magadcs/version.hpp"

int main(int argc, char** argv) try {
  CLI::App app{
      "magadcs: design and verify magnetorquer-only three-axis attitude control of small "
      "satellites.\nUnits: SI in the library; nT, km and degrees at this command line, as labelled."};
  app.set_version_flag("--version", std::string("magadcs ") + magadcs::kVersion);
  app.require_subcommand(1);
  auto run_field = magadcs::cli::add_field_command(app);
  auto run_simulate = magadcs::cli::add_simulate_command(app);
  auto run_design = magadcs::cli::add_design_command(app);
  auto run_floquet = magadcs::cli::add_floquet_command(app);
  auto run_optimize = magadcs::cli::add_optimize_command(app);
  auto run_tune = magadcs::cli::add_tune_command(app);
  auto run_robustness = magadcs::cli::add_robustness_command(app);
  auto run_run = magadcs::cli::add_run_command(app);
  auto run_reproduce = magadcs::cli::add_reproduce_command(app);
  auto run_coil = magadcs::cli::add_coil_command(app);
  auto run_analyze = magadcs::cli::add_analyze_command(app);
  auto run_campaign = magadcs::cli::add_campaign_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // a bad command line is bad input like any other: "error: ..." and exit status 2
    std::cerr << "error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  }
  try {
    if (app.got_subcommand("field")) return run_field();
    if (app.got_subcommand("simulate")) return run_simulate();
    if (app.got_subcommand("design")) return run_design();
    if (app.got_subcommand("floquet")) return run_floquet();
    if (app.got_subcommand("optimize")) return run_optimize();
    if (app.got_subcommand("tune")) return run_tune();
    if (app.got_subcommand("robustness")) return run_robustness();
    if (app.got_subcommand("run")) return run_run();
    if (app.got_subcommand("reproduce")) return run_reproduce();
    if (app.got_subcommand("coil")) return run_coil();
    if (app.got_subcommand("analyze")) return run_analyze();
    if (app.got_subcommand("campaign")) return run_campaign();
  } catch (const magadcs::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << "\n";
    return 3;
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "error: internal: " << e.what() << "\n";
  return 3;
}
