// `regolith bench`: throughput on a dense, settled, polydisperse bed (Hooke + tangential
// history + sds rolling resistance), the same bed and parameters as the LAMMPS and LIGGGHTS
// decks in tests/bench/peers/. Prints the time per stage and `particle_steps_per_second=X`.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "sim/setup.hpp"

namespace regolith {

namespace {

// kB of a /proc/self/status field (VmRSS, VmHWM).
double status_kb(const std::string& field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1));
  return 0;
}

Scenario bench_scenario(std::size_t grains, const std::string& cache) {
  Scenario s;
  s.path = "bench";
  s.name = "bench";
  s.gravity = Vec3(0, 0, -9.81);
  Material m;
  m.name = "bench";
  m.density = 2500;
  m.restitution_normal = 0.5;
  m.restitution_tangential = 0.5;
  m.friction_static = 0.5;
  m.friction_rolling = 0.1;
  s.materials = {m};
  s.material_index["bench"] = 0;
  s.contact.k_n = 2.0e4;  // N/m
  s.contact.models.rolling = RollingModel::kSds;
  s.timestep.dt = 1.5e-5;                                      // s, ~ t_c / 38
  s.timestep.skin = 1e-3;                                      // m
  const double side = 0.20 * std::sqrt(double(grains) / 2e4);  // m: same bed height at any N
  const Vec3 normals[] = {Vec3::UnitZ(), Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                          -Vec3::UnitY()};
  const Vec3 points[] = {Vec3::Zero(), Vec3::Zero(), Vec3(side, 0, 0), Vec3::Zero(),
                         Vec3(0, side, 0)};
  const char* names[] = {"floor", "x_lo", "x_hi", "y_lo", "y_hi"};
  for (int k = 0; k < 5; ++k) {
    Wall w;
    w.name = names[k];
    w.shape = WallShape::kPlane;
    w.origin0 = points[k];
    const Vec3 e3 = normals[k];
    Vec3 e1 = std::abs(e3.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    e1 = (e1 - e1.dot(e3) * e3).normalized();
    w.frame0.col(0) = e1;
    w.frame0.col(1) = e3.cross(e1);
    w.frame0.col(2) = e3;
    s.walls.push_back(w);
  }
  s.bed.enabled = true;
  s.bed.count = grains;
  s.bed.size.kind = SizeDistribution::Kind::kUniform;
  s.bed.size.r_min = 4.5e-3;
  s.bed.size.r_max = 5.5e-3;
  s.bed.region.kind = BedRegion::Kind::kBox;
  // a random packing, as the peers' beds: cubic fill, settled on a spring 4x stiffer (half the
  // step) because grains fall ~0.5 m; the timed run then uses k_n = 2e4 N/m
  s.bed.region.lattice = BedRegion::Lattice::kCubic;
  s.bed.settle_stiffness_factor = 4.0;
  s.bed.region.lo = Vec3::Zero();
  s.bed.region.hi = Vec3(side, side, 5.0);
  s.bed.gap = 0.0;
  s.bed.settle_time_max = 1.2;  // s
  s.bed.save = cache + "/bed_" + std::to_string(grains) + ".h5";
  // what the cached bed depends on beyond k_n, dt and skin (scenario files get this from TOML)
  s.bed_inputs = "bench v2: uniform 4.5-5.5 mm, cubic fill, settle stiffness x4, N = " +
                 std::to_string(grains);
  s.duration = 1.0;
  return s;
}

}  // namespace

int command_bench(const BenchOptions& o) {
  std::filesystem::create_directories(o.bed_cache);
  const Scenario s = bench_scenario(o.grains, o.bed_cache);
  ProgressLine settle_line("settling bench bed", s.bed.settle_time_max, 2.0);
  Setup setup = build_setup(s, o.threads, [&](double t, long long step, double ke, double thr) {
    char extra[96];
    std::snprintf(extra, sizeof extra, "KE/grain %.3g J (target %.3g)", ke, thr);
    settle_line.update(t, step, s.bed.count, extra);
  });
  settle_line.finish();
  Simulation& sim = *setup.sim;
  // untimed: warm up caches and lists, and let the bed settled on the stiffer spring relax
  for (int k = 0; k < 2000; ++k) sim.step();
  sim.profile().reset();
  const auto rebuilds0 = sim.neighbours().rebuilds;
  double contacts = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < o.steps; ++k) {
    sim.step();
    contacts += double(sim.diagnostics().contacts + sim.diagnostics().wall_contacts);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = double(sim.grains.size());
  const double psps = n * o.steps / wall;
  std::printf("bench: %zu grains, %d threads, %d steps in %.3f s (bed %s)\n", sim.grains.size(),
              o.threads, o.steps, wall, setup.bed_from_cache ? "from cache" : "settled now");
  std::printf("contacts per grain: %.2f (grain-grain pairs and wall contacts, counted once)\n",
              contacts / o.steps / n);
  std::printf("neighbour list entries per grain: %.2f (skin %.3g m)\n",
              double(sim.neighbours().pair_count()) / n, sim.settings().skin);
  std::printf("neighbour rebuilds: %lld\n",
              static_cast<long long>(sim.neighbours().rebuilds - rebuilds0));
  Profile& p = sim.profile();
  for (int k = 0; k < int(Stage::kCount); ++k)
    std::printf("  stage %-14s %8.3f s  %5.1f%%\n", std::string(kStageNames[k]).c_str(),
                p.seconds(Stage(k)), 100 * p.seconds(Stage(k)) / std::max(p.total(), 1e-12));
  std::printf("memory per grain: %.0f B resident now, %.0f B peak\n", status_kb("VmRSS") * 1024 / n,
              status_kb("VmHWM") * 1024 / n);
  std::printf("particle_steps_per_second=%.4g\n", psps);
  return 0;
}

}  // namespace regolith
