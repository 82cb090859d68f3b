// regolith: soft-sphere DEM of spacecraft-regolith interaction. See README.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <new>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/run_reader.hpp"
#include "io/scenario_reader.hpp"
#include "io/toml_reader.hpp"

namespace {

// OpenMP threads that wait at the end of a parallel region spin for a long while before they
// sleep (libgomp's default). When another process shares the cores, a spinning thread takes the
// core its descheduled partner needs, and a 2-thread run fell to 0.4x a 1-thread run (measured
// with `regolith bench --grains 20000` beside one busy process: 1.9e6 against 5.0e6 particle-
// steps/s). Spinning briefly (GOMP_SPINCOUNT=1000) gives 4.6e6 there and 5.9e6 on an idle
// machine (5.1-5.5e6 with the default). libgomp reads the variable when it loads, before main,
// so the program sets it and starts itself again, once, unless the user chose a wait policy.
void prefer_short_spin_waits(char** argv) {
  if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;
  if (setenv("GOMP_SPINCOUNT", "1000", 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
}

// CLI11 answers a mistyped command with "A subcommand is required", which does not say what was
// typed: name the word, the commands there are, and the nearest of them.
bool unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::vector<std::string> known;
  for (const CLI::App* c : app.get_subcommands({})) known.push_back(c->get_name());
  if (std::find(known.begin(), known.end(), word) != known.end()) return false;
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  std::cerr << "error: unknown command '" << word << "' (known: " << list << ")"
            << regolith::did_you_mean(word, known) << "\nRun with --help for more information.\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  prefer_short_spin_waits(argv);
  CLI::App app{"regolith: soft-sphere granular dynamics for spacecraft-regolith interaction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("regolith ") + regolith::version());

  regolith::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario; writes HDF5 + XDMF + CSV to --out");
  run_cmd->add_option("scenario", run.scenario, "scenario TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out_dir, "output directory")->capture_default_str();
  run_cmd->add_option("--set", run.overrides, "override a scenario key: --set contact.k_n=1e5");
  auto* restart = run_cmd->add_option(
      "--restart", run.restart,
      "continue from this checkpoint, appending to the run's own HDF5, XDMF and CSV files");
  run_cmd
      ->add_flag("--restart-new-file", run.restart_new_file,
                 "with --restart: write the continuation to new files NAME_from_step_N.*")
      ->needs(restart);
  run_cmd
      ->add_flag("--allow-changed-scenario", run.allow_changed_scenario,
                 "with --restart: continue even if the scenario differs from the one that wrote "
                 "the checkpoint (grains, materials, contact law, walls, bodies, joints, gravity, "
                 "time step)")
      ->needs(restart);
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (default: the scenario's)")
      ->check(CLI::Range(1, int(regolith::kMaxThreads)));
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
  auto* bench_cmd = app.add_subcommand(
      "bench", "throughput on a dense settled polydisperse bed, or on a bench case (a scenario)");
  auto* bench_case =
      bench_cmd
          ->add_option("case", bench.scenario,
                       "bench case: a scenario TOML file (tests/bench/cases/); without one, the "
                       "built-in bed of --grains grains")
          ->check(CLI::ExistingFile);
  bench_cmd->add_option("--set", bench.overrides, "override a key of the case")->needs(bench_case);
  bench_cmd->add_option("--grains", bench.grains, "number of grains of the built-in bed")
      ->capture_default_str()
      ->excludes(bench_case);
  bench_cmd->add_option("--threads", bench.threads, "OpenMP threads")
      ->capture_default_str()
      ->check(CLI::Range(1, int(regolith::kMaxThreads)));
  bench_cmd->add_flag("--adapt-threads", bench.adapt_threads,
                      "run each step on the fastest of 1 .. --threads threads, as `run` does "
                      "(simulation.adapt_threads); without it every step uses --threads");
  bench_cmd->add_flag("--scalar-pairs", bench.scalar_pairs,
                      "compute grain-grain contacts one at a time, not side by side (the same "
                      "results; for timing the two)");
  bench_cmd->add_option("--steps", bench.steps, "timed steps")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  bench_cmd
      ->add_option("--warmup", bench.warmup,
                   "untimed steps before the timed ones (default 2000 for the built-in "
                   "bed, 500 for a case)")
      ->check(CLI::NonNegativeNumber);
  bench_cmd
      ->add_flag("--mesh", bench.mesh,
                 "container as one ~10,000-triangle mesh (wavy floor) instead of planes")
      ->excludes(bench_case);
  bench_cmd
      ->add_option("--bed-cache", bench.bed_cache,
                   "folder for the settled beds of the built-in bed (a case saves its bed where "
                   "grains.bed.save says)")
      ->capture_default_str()
      ->excludes(bench_case);

  regolith::ExportOptions exp;
  auto* exp_cmd = app.add_subcommand(
      "export-bed",
      "write the grains a scenario starts from (or a checkpoint's) to OUT.csv or OUT.data "
      "(LAMMPS, atom_style sphere)");
  exp_cmd->add_option("scenario", exp.scenario, "scenario TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  exp_cmd->add_option("out", exp.out, "OUT.csv or OUT.data")->required();
  exp_cmd->add_option("--set", exp.overrides, "override a scenario key");
  exp_cmd
      ->add_option("--checkpoint", exp.checkpoint,
                   "the grains of this checkpoint (a run's NAME_checkpoint.h5 or a saved bed), "
                   "named by the scenario's materials")
      ->check(CLI::ExistingFile);
  exp_cmd
      ->add_option("--threads", exp.threads,
                   "OpenMP threads for settling a bed (default: the scenario's)")
      ->check(CLI::Range(1, int(regolith::kMaxThreads)));

  regolith::RenderOptions ren;
  auto* ren_cmd = app.add_subcommand(
      "render",
      "a picture (PNG) of a run's grains and walls at the snapshot nearest --time, no ParaView "
      "needed");
  ren_cmd->add_option("run", ren.run, "the run file, OUT/STEM.h5")->required();
  ren_cmd->add_option("--time", ren.time, "simulated time (s); default: the last snapshot");
  ren_cmd->add_option("--out", ren.out, "the picture to write, FILE.png")->required();
  ren_cmd->add_option("--width", ren.width, "pixels")->capture_default_str();
  ren_cmd->add_option("--height", ren.height, "pixels")->capture_default_str();
  ren_cmd->add_option("--color", ren.color, "colour grains by height, speed or material")
      ->capture_default_str();
  ren_cmd->add_option("--cut", ren.cut,
                      "cut-away: x, y or z keeps the grains below the middle along that axis "
                      "(-x, -y, -z: above it), seen from the open side");
  ren_cmd->add_option("--cut-at", ren.cut_at, "where the cut lies along its axis (m)");
  ren_cmd->add_option(
      "--azimuth-deg", ren.azimuth_deg,
      "camera direction around z from +x, degrees (default -60, or facing the cut)");
  ren_cmd
      ->add_option("--elevation-deg", ren.elevation_deg, "camera height above the horizon, degrees")
      ->capture_default_str();
  ren_cmd->add_option("--samples", ren.samples, "rays per pixel along each side (antialiasing)")
      ->capture_default_str();

  std::string scenario_run;
  auto* scen_cmd = app.add_subcommand(
      "scenario",
      "print the resolved scenario a run file holds (TOML: presets and defaults written out, the "
      "derived k_n and dt as numbers); it runs again as it stands");
  scen_cmd->add_option("run", scenario_run, "the run file, OUT/STEM.h5")->required();

  auto* models_cmd = app.add_subcommand(
      "models", "list the contact sub-models and the material keys each reads (Markdown)");
  auto* outputs_cmd = app.add_subcommand(
      "outputs",
      "list every recorded output quantity with its unit, shape and sampling (Markdown)");

  // CLI11's own refusals (a scenario file that does not exist, an unknown option) are bad input
  // like any InputError: exit code 2 (docs/scenarios.md), not CLI11's codes (105 for a missing
  // file). --help still exits 0.
  if (unknown_command(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*run_cmd) return regolith::command_run(run);
    if (*val_cmd) return regolith::command_validate(validate_scenario, validate_overrides);
    if (*bench_cmd) return regolith::command_bench(bench);
    if (*exp_cmd) return regolith::command_export_bed(exp);
    if (*ren_cmd) {
      ren.elevation_set = ren_cmd->count("--elevation-deg") > 0;
      return regolith::command_render(ren);
    }
    if (*scen_cmd) {
      std::cout << regolith::read_run_snapshot(scenario_run).scenario;
      return 0;
    }
    if (*models_cmd) return regolith::command_models();
    if (*outputs_cmd) return regolith::command_outputs();
  } catch (const regolith::InstabilityError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const regolith::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory: the run needs more memory than this machine has\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
