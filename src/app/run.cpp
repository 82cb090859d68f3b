// `regolith run` and `regolith validate`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/run_output.hpp"
#include "io/scenario.hpp"
#include "sim/setup.hpp"

namespace regolith {

namespace {

// Penetration of a named grain (an impactor) below the undisturbed bed surface.
struct PenetrationProbe {
  std::string name;
  std::size_t slot;
  double surface_z;  // m, mean top of the 10 highest bed grains in the column under the grain
};

PenetrationProbe make_probe(const ProbeSpec& spec, const Scenario& s, const Setup& setup) {
  std::size_t k = 0;
  while (s.grains[k].name != spec.grain) ++k;
  const Particles& p = setup.sim->grains;
  PenetrationProbe probe{spec.grain, setup.named_grain[k], 0};
  const Vec3 x = p.position[probe.slot];
  const double column = spec.column_radius > 0 ? spec.column_radius : p.radius[probe.slot];
  std::vector<double> tops;
  for (std::size_t i = 0; i < setup.bed_grains; ++i)
    if (std::hypot(p.position[i].x() - x.x(), p.position[i].y() - x.y()) < column)
      tops.push_back(p.position[i].z() + p.radius[i]);
  if (tops.empty())
    throw InputError(s.path.string(), "probes", spec.grain,
                     "no bed grain lies under the probe's grain: cannot find the bed surface");
  std::sort(tops.begin(), tops.end(), std::greater<double>());
  const std::size_t n = std::min<std::size_t>(10, tops.size());
  for (std::size_t i = 0; i < n; ++i) probe.surface_z += tops[i] / n;
  return probe;
}

std::vector<TimeSeriesColumn> columns_for(const Simulation& sim,
                                          const std::vector<PenetrationProbe>& probes) {
  std::vector<TimeSeriesColumn> c = {
      {"kinetic_energy", "J", 1, "translational + rotational kinetic energy of all grains"},
      {"max_overlap_ratio", "1", 1, "largest overlap / smaller radius over all contacts"},
      {"contacts", "1", 1, "grain-grain contacts"},
      {"wall_contacts", "1", 1, "grain-wall contacts"},
  };
  for (const Wall& w : sim.walls) {
    c.push_back({"wall_force/" + w.name, "N", 3, "force of the grains on the wall"});
    c.push_back({"wall_torque/" + w.name, "N m", 3, "torque of the grains about the wall origin"});
  }
  for (const auto& p : probes) {
    c.push_back({"penetration_depth/" + p.name, "m", 1,
                 "depth of the grain's lowest point below the undisturbed bed surface"});
    c.push_back({"probe_position/" + p.name, "m", 3, "centre of the grain"});
    c.push_back({"probe_velocity/" + p.name, "m/s", 3, "velocity of the grain"});
    c.push_back(
        {"probe_contact_force/" + p.name, "N", 3, "contact force on the grain (no gravity)"});
  }
  return c;
}

std::vector<double> row_for(const Simulation& sim, const std::vector<PenetrationProbe>& probes) {
  const StepDiagnostics& d = sim.diagnostics();
  std::vector<double> r = {sim.kinetic_energy(), d.max_overlap_ratio, double(d.contacts),
                           double(d.wall_contacts)};
  auto push3 = [&](const Vec3& v) { r.insert(r.end(), {v.x(), v.y(), v.z()}); };
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    push3(d.wall_force[w]);
    push3(d.wall_torque[w]);
  }
  const Particles& p = sim.grains;
  for (const auto& pr : probes) {
    r.push_back(pr.surface_z - (p.position[pr.slot].z() - p.radius[pr.slot]));
    push3(p.position[pr.slot]);
    push3(p.velocity[pr.slot]);
    push3(p.force[pr.slot] - p.mass[pr.slot] * sim.settings().gravity);
  }
  return r;
}

std::int64_t every(double interval, double fallback, double dt) {
  const double i = interval > 0 ? interval : fallback;
  return std::max<std::int64_t>(1, std::llround(i / dt));
}

}  // namespace

int command_validate(const std::string& file, const std::vector<std::string>& overrides) {
  const Scenario s = load_scenario(file, overrides);
  const Particles masses = grain_masses(s);
  const DerivedTimestep d = derive_timestep(s, masses);
  std::cout << "scenario " << s.path.string() << " is valid: '" << s.name << "', " << masses.size()
            << " grains, " << s.walls.size() << " walls, " << s.materials.size()
            << " materials, duration " << s.duration << " s\n"
            << describe(d, s);
  return 0;
}

int command_run(const RunOptions& o) {
  namespace fs = std::filesystem;
  const Scenario s = load_scenario(o.scenario, o.overrides);
  const int threads = o.threads > 0 ? o.threads : s.threads;
  fs::create_directories(o.out_dir);

  std::cerr << "regolith: scenario '" << s.name << "' (" << s.path.string() << "), " << threads
            << " thread(s)\n";
  ProgressLine settle_line("settling bed", s.bed.settle_time_max, 2.0);
  Setup setup = build_setup(s, threads, [&](double t, long long step, double ke, double thr) {
    std::ostringstream e;
    e.precision(3);
    e << "KE/grain " << ke << " J (target " << thr << ")";
    settle_line.update(t, step, s.bed.count, e.str());
  });
  settle_line.finish();
  Simulation& sim = *setup.sim;
  if (s.bed.enabled)
    std::cerr << "regolith: bed of " << setup.bed_grains << " grains "
              << (setup.bed_from_cache ? "loaded from " + s.bed.save : "settled") << "\n";
  std::cerr << describe(setup.timestep, s);

  std::vector<PenetrationProbe> probes;
  for (const ProbeSpec& p : s.probes) probes.push_back(make_probe(p, s, setup));

  std::string stem = s.name;
  if (!o.restart.empty()) {
    const CheckpointState c = read_checkpoint(o.restart);
    if (c.threads != threads)
      std::cerr << "warning: the checkpoint was written with " << c.threads << " thread(s); with "
                << threads << " the restart is not bit-identical\n";
    sim.restore(c);
    stem += "_from_step_" + std::to_string(c.step);
  }
  std::ostringstream header;
  header << "# resolved scenario of regolith run '" << s.name
         << "'\n# derived: k_n = " << setup.timestep.k_n << " N/m, dt = " << setup.timestep.dt
         << " s, skin = " << setup.timestep.skin << " m\n"
         << s.resolved_toml << "\n";
  std::vector<std::string> material_names;
  for (const Material& m : s.materials) material_names.push_back(m.name);
  RunOutput out(o.out_dir, stem, header.str(), material_names, sim.grains,
                columns_for(sim, probes));

  const double dt = sim.settings().dt;
  const std::int64_t total_steps = std::llround(s.duration / dt);
  const std::int64_t snap_every = every(s.output.snapshot_interval, s.duration / 50, dt);
  const std::int64_t row_every = every(s.output.timeseries_interval, s.duration / 1000, dt);
  const std::int64_t ckpt_every = every(s.output.checkpoint_interval, s.duration / 10, dt);
  const fs::path ckpt_path = fs::path(o.out_dir) / (s.name + "_checkpoint.h5");

  auto emit = [&](std::int64_t k) {
    ScopedStage st(sim.profile(), Stage::kOutput);
    if (k % row_every == 0) out.append_row(sim.time(), k, row_for(sim, probes));
    if (k % snap_every == 0) out.write_snapshot(sim.time(), k, sim.grains);
    if (k % ckpt_every == 0 && k > 0) write_checkpoint(ckpt_path, sim.checkpoint(s.resolved_toml));
  };
  if (o.restart.empty()) emit(sim.step_index());  // a restart's first state is already on file
  ProgressLine line("run", s.duration, s.output.progress_interval);
  sim.profile().reset();
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t first = sim.step_index();
  try {
    while (sim.step_index() < total_steps) {
      sim.step();
      emit(sim.step_index());
      line.update(sim.time(), sim.step_index(), sim.grains.size());
    }
  } catch (const InstabilityError& e) {
    line.finish();
    out.flush();
    std::cerr << "error: " << e.what() << "\n"
              << "The last good checkpoint is kept: " << ckpt_path.string() << "\n";
    return 3;
  }
  line.finish();
  if (sim.step_index() % snap_every != 0)
    out.write_snapshot(sim.time(), sim.step_index(), sim.grains);
  if (sim.step_index() % row_every != 0)
    out.append_row(sim.time(), sim.step_index(), row_for(sim, probes));
  write_checkpoint(ckpt_path, sim.checkpoint(s.resolved_toml));
  out.flush();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double steps = double(sim.step_index() - first);
  std::cerr << "regolith: " << steps << " steps of " << sim.grains.size() << " grains in " << wall
            << " s: " << steps * sim.grains.size() / std::max(wall, 1e-9) << " particle-steps/s\n";
  for (const auto& p : probes) {
    std::cerr << "regolith: final penetration depth of '" << p.name << "' = "
              << p.surface_z - (sim.grains.position[p.slot].z() - sim.grains.radius[p.slot])
              << " m\n";
  }
  if (o.profile) {
    Profile& pr = sim.profile();
    for (int k = 0; k < int(Stage::kCount); ++k)
      std::cerr << "  " << kStageNames[k] << ": " << pr.seconds(Stage(k)) << " s ("
                << 100 * pr.seconds(Stage(k)) / std::max(pr.total(), 1e-12) << "%)\n";
  }
  std::cout << "wrote " << out.h5_path().string() << ", " << out.xdmf_path().string() << ", "
            << out.csv_path().string() << ", " << ckpt_path.string() << "\n";
  return 0;
}

}  // namespace regolith
