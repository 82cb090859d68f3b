// `regolith bench`: throughput on a dense, settled, polydisperse bed (Hooke + tangential
// history + sds rolling resistance), the same bed and parameters as the LAMMPS and LIGGGHTS
// decks in tests/bench/peers/, or on a bench case: any scenario file (tests/bench/cases/), set
// up as `run` would (bed settled or loaded, file, checkpoint). Prints the time per stage and
// `particle_steps_per_second=X`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <tuple>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "sim/force_passes.hpp"
#include "sim/setup.hpp"
#include "walls/mesh_contact.hpp"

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

// The container as one open mesh ("cup") of about 10,000 triangles: a wavy floor
// z = 2 mm sin(2 pi x / 4 cm) sin(2 pi y / 4 cm) on a 50 x 50 grid (skinny-free but nowhere
// coplanar: convex and concave edges everywhere) and four flat sides 1 m tall on 10 x 62 grids.
TriangleMesh bench_cup(double side) {
  TriangleMesh m;
  m.source = "bench cup";
  const double height = 1.0;
  auto floor_z = [](double x, double y) {
    return 2e-3 * std::sin(2 * kPi * x / 0.04) * std::sin(2 * kPi * y / 0.04);
  };
  // vertex lattice on each face; shared edges of faces are welded by construction
  const int nf = 50, ns = 10, nh = 62;
  std::map<std::tuple<long, long, long>, std::uint32_t> index;
  auto vertex = [&](double x, double y, double z) {
    const auto key =
        std::make_tuple(std::lround(x * 1e7), std::lround(y * 1e7), std::lround(z * 1e7));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const std::uint32_t i = std::uint32_t(m.vertices.size());
    m.vertices.emplace_back(x, y, z);
    index[key] = i;
    return i;
  };
  auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    m.triangles.push_back({a, b, c});  // a-b-c-d counter-clockwise seen from the grains
    m.triangles.push_back({a, c, d});
  };
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < nf; ++j) {
      const double x0 = side * i / nf, x1 = side * (i + 1) / nf;
      const double y0 = side * j / nf, y1 = side * (j + 1) / nf;
      quad(vertex(x0, y0, floor_z(x0, y0)), vertex(x1, y0, floor_z(x1, y0)),
           vertex(x1, y1, floor_z(x1, y1)), vertex(x0, y1, floor_z(x0, y1)));
    }
  // sides: the floor's boundary vertices continue upwards; the first row joins the floor edge
  auto side_strip = [&](auto point) {  // point(u in [0,1], z) along one side
    for (int i = 0; i < nf; i += nf / ns)
      for (int k = 0; k < nh; ++k) {
        const double u0 = double(i) / nf, u1 = double(i + nf / ns) / nf;
        auto at = [&](double u, int kk) {
          const Vec3 p0 = point(u, 0.0);
          const double z = kk == 0 ? floor_z(p0.x(), p0.y()) : height * kk / nh;
          const Vec3 p = point(u, z);
          return vertex(p.x(), p.y(), p.z());
        };
        // the floor edge between u0 and u1 has nf/ns floor vertices: fan them into the strip
        if (k == 0) {
          const std::uint32_t top0 = at(u0, 1), top1 = at(u1, 1);
          std::uint32_t prev = at(u0, 0);
          for (int q = 1; q <= nf / ns; ++q) {
            const std::uint32_t next = at(double(i + q) / nf, 0);
            m.triangles.push_back({prev, next, top0});
            prev = next;
          }
          m.triangles.push_back({prev, top1, top0});
        } else {
          quad(at(u0, k), at(u1, k), at(u1, k + 1), at(u0, k + 1));
        }
      }
  };
  side_strip([&](double u, double z) { return Vec3(side * (1 - u), 0, z); });     // y = 0
  side_strip([&](double u, double z) { return Vec3(side, side * (1 - u), z); });  // x = side
  side_strip([&](double u, double z) { return Vec3(side * u, side, z); });        // y = side
  side_strip([&](double u, double z) { return Vec3(0, side * u, z); });           // x = 0
  return m;
}

Scenario bench_scenario(std::size_t grains, const std::string& cache, bool mesh) {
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
  for (int k = 0; k < (mesh ? 0 : 5); ++k) {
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
  if (mesh) {
    Wall w;
    w.name = "cup";
    w.shape = WallShape::kMesh;
    w.mesh = build_mesh_geometry(bench_cup(side));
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
  s.bed.region.lo = Vec3(0, 0, mesh ? 2.5e-3 : 0.0);  // above the wavy floor's crests
  s.bed.region.hi = Vec3(side, side, 5.0);
  s.bed.gap = 0.0;
  s.bed.settle_time_max = 1.2;  // s
  s.bed.save = cache + "/bed_" + std::to_string(grains) + (mesh ? "_cup" : "") + ".h5";
  // what the cached bed depends on beyond k_n, dt and skin (scenario files get this from TOML)
  s.bed_inputs =
      "bench v3 (slab-major sort): uniform 4.5-5.5 mm, cubic fill, settle stiffness x4, N = " +
      std::to_string(grains) + (mesh ? ", mesh cup v1" : "");
  s.duration = 1.0;
  return s;
}

// Where a bench's grains came from, for the summary line.
std::string grain_origin(const Scenario& s, const Setup& setup) {
  std::string origin;
  auto add = [&](const std::string& part) { origin += (origin.empty() ? "" : ", ") + part; };
  if (!s.grains_checkpoint.empty()) add("checkpoint " + s.grains_checkpoint);
  if (s.bed.enabled) add(setup.bed_from_cache ? "bed from cache" : "bed settled now");
  if (setup.file_grains > 0)
    add(std::to_string(setup.file_grains) + " grains from " + s.grains_file);
  if (!s.grains.empty()) add(std::to_string(s.grains.size()) + " listed grains");
  return origin;
}

}  // namespace

int command_bench(const BenchOptions& o) {
  Scenario s;
  if (o.scenario.empty()) {
    if (o.grains == 0) throw InputError("--grains 0: must be >= 1");
    const std::string too_many = grain_count_problem(o.grains);
    if (!too_many.empty())
      throw InputError("--grains " + std::to_string(o.grains) + ": " + too_many);
    std::filesystem::create_directories(o.bed_cache);
    s = bench_scenario(o.grains, o.bed_cache, o.mesh);
    if (o.mesh)
      std::printf("bench: container = one mesh of %zu triangles (wavy floor, flat sides)\n",
                  s.walls[0].mesh->mesh.triangles.size());
  } else {
    // a bench case is a scenario: its bed is settled (or loaded) by the normal set-up
    s = load_scenario(o.scenario, o.overrides);
    std::printf("bench: case %s ('%s')\n", s.path.string().c_str(), s.name.c_str());
  }
  s.adapt_threads = o.adapt_threads;
  if (o.scalar_pairs) set_pair_kernel(PairKernel::kScalar);
  ProgressLine settle_line("settling bench bed", s.bed.settle_time_max, 2.0);
  Setup setup = build_setup(
      s, o.threads, [&](SettlePhase, double t, double, long long step, double ke, double thr) {
        char extra[96];
        std::snprintf(extra, sizeof extra, "KE/grain %.3g J (target %.3g)", ke, thr);
        settle_line.update(t, step, s.bed.count, extra);
      });
  settle_line.finish();
  Simulation& sim = *setup.sim;
  // untimed: warm up caches and lists, and let a bed settled on a stiffer spring relax
  const int warmup = o.warmup >= 0 ? o.warmup : o.scenario.empty() ? 2000 : 500;
  for (int k = 0; k < warmup; ++k) sim.step();
  sim.profile().reset();
  const auto rebuilds0 = sim.neighbours().rebuilds;
  double contacts = 0, wall_contacts = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < o.steps; ++k) {
    sim.step();
    contacts += double(sim.diagnostics().contacts + sim.diagnostics().wall_contacts);
    wall_contacts += double(sim.diagnostics().wall_contacts);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = double(sim.grains.size());
  const double psps = n * o.steps / wall;
  const bool mesh_walls = std::any_of(s.walls.begin(), s.walls.end(),
                                      [](const Wall& w) { return w.shape == WallShape::kMesh; });
  std::printf("bench: %zu grains, %d threads, %d steps in %.3f s after %d untimed (%s)\n",
              sim.grains.size(), o.threads, o.steps, wall, warmup, grain_origin(s, setup).c_str());
  std::printf("grain-grain kernel: %s\n", pair_kernel_name(sim.pair_table()).c_str());
  std::printf("contacts per grain: %.2f (grain-grain pairs and wall contacts, counted once)\n",
              contacts / o.steps / n);
  std::printf("wall%s contacts per step: %.0f\n", mesh_walls ? " (mesh)" : "",
              wall_contacts / o.steps);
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
  std::size_t state = 0;
  for (const auto& [what, b] : sim.memory_breakdown()) {
    std::printf("  memory %-52s %8.1f B/grain\n", what.c_str(), double(b) / n);
    state += b;
  }
  std::printf("  memory %-52s %8.1f B/grain (the rest of the resident memory: libraries, set-up)\n",
              "state in total", double(state) / n);
  std::printf("peak_rss_bytes_per_grain=%.0f\n", status_kb("VmHWM") * 1024 / n);
  if (o.adapt_threads) std::printf("%s\n", sim.governor().report().c_str());
  std::printf("particle_steps_per_second=%.4g\n", psps);
  return 0;
}

}  // namespace regolith
