// regolith: soft-sphere DEM of spacecraft-regolith interaction. See README.md.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"regolith: soft-sphere granular dynamics for spacecraft-regolith interaction"};
  app.require_subcommand(1);

  regolith::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario; writes HDF5 + XDMF + CSV to --out");
  run_cmd->add_option("scenario", run.scenario, "scenario TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out_dir, "output directory")->capture_default_str();
  run_cmd->add_option("--set", run.overrides, "override a scenario key: --set contact.k_n=1e5");
  run_cmd->add_option("--restart", run.restart, "continue from this checkpoint");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (default: the scenario's)");
  run_cmd->add_flag("--profile", run.profile, "print the time spent in each stage of a step");

  std::string validate_scenario;
  std::vector<std::string> validate_overrides;
  auto* val_cmd =
      app.add_subcommand("validate", "check a scenario and print the derived k_n and dt");
  val_cmd->add_option("scenario", validate_scenario, "scenario TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  val_cmd->add_option("--set", validate_overrides, "override a scenario key");

  regolith::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "throughput on a dense settled polydisperse bed");
  bench_cmd->add_option("--grains", bench.grains, "number of grains")->capture_default_str();
  bench_cmd->add_option("--threads", bench.threads, "OpenMP threads")->capture_default_str();
  bench_cmd->add_option("--steps", bench.steps, "timed steps")->capture_default_str();
  bench_cmd->add_flag("--mesh", bench.mesh,
                      "container as one ~10,000-triangle mesh (wavy floor) instead of planes");
  bench_cmd->add_option("--bed-cache", bench.bed_cache, "folder for the settled beds")
      ->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run_cmd) return regolith::command_run(run);
    if (*val_cmd) return regolith::command_validate(validate_scenario, validate_overrides);
    if (*bench_cmd) return regolith::command_bench(bench);
  } catch (const regolith::InstabilityError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const regolith::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
