// Periodic boundaries (granular/pair_geometry.hpp), against answers known without the code: the
// neighbour list of a periodic box holds exactly the nearest-image pairs brute force finds; a
// pair touching across a face feels the force of the same pair inside the box; grains crossing a
// face keep their momentum and contact history (their unwrapped trajectories are those of open
// space); a periodic bed tiled n x n has the same pressure per grain on its floor; restarts and
// thread counts leave the trajectories bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <utility>

#include "../support/harness.hpp"
#include "granular/neighbour_list.hpp"
#include "sim/checkpoint_state.hpp"
#include "sim/simulation.hpp"

namespace regolith {
namespace {

PeriodicBox box_of(bool px, bool py, bool pz, const Vec3& lo, const Vec3& hi) {
  PeriodicBox b;
  b.periodic = {px, py, pz};
  b.lo = lo;
  b.hi = hi;
  return b;
}

// ---- the neighbour list ----------------------------------------------------------------------

// Pairs closer than r_i + r_j + skin through their nearest image, by brute force, written
// here from the definition (every one of the 27 images tried), not through PairSpace.
std::set<std::pair<int, int>> brute_force(const Particles& p, double skin, const PeriodicBox& b) {
  std::set<std::pair<int, int>> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      double best = std::numeric_limits<double>::infinity();
      for (int a = -1; a <= 1; ++a)
        for (int c = -1; c <= 1; ++c)
          for (int e = -1; e <= 1; ++e) {
            const int k[3] = {a, c, e};
            Vec3 shift = Vec3::Zero();
            bool ok = true;
            for (int ax = 0; ax < 3; ++ax) {
              if (k[ax] != 0 && !b.periodic[ax]) ok = false;
              shift[ax] = k[ax] * (b.hi[ax] - b.lo[ax]);
            }
            if (ok) best = std::min(best, (p.position[j] + shift - p.position[i]).norm());
          }
      if (best < cut) s.insert({int(i), int(j)});
    }
  return s;
}

struct ListCase {
  std::array<bool, 3> periodic;
  double box;  // m, edge of the cubic box
  bool intruder;
  int threads;
};

class PeriodicList : public ::testing::TestWithParam<ListCase> {};

TEST_P(PeriodicList, HoldsTheNearestImagePairsOfBruteForceAndSlabsThatNeverMeet) {
  const ListCase c = GetParam();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r_min = 1e-3, r_max = 3e-3, skin = 5e-4;
  const PeriodicBox b =
      box_of(c.periodic[0], c.periodic[1], c.periodic[2], Vec3::Zero(), Vec3::Constant(c.box));
  Particles p;
  for (int i = 0; i < 600; ++i)
    p.add(i, c.box * Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), Vec3::Zero(),
          r_min + (r_max - r_min) * u(rng), 2500, 0);
  if (c.intruder)  // kept out of the grid (> 4 x the median radius), near a corner of the box
    p.add(600, Vec3(0.02, 0.3, 0.5) * c.box, Vec3::Zero(), Vec3::Zero(), 0.012, 2500, 0);
  NeighbourList nl;
  nl.configure(p.radius, skin);
  nl.set_box(b);
  nl.rebuild(p, c.threads);
  std::set<std::pair<int, int>> got;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const int a = int(i), j = int(nl.partner[k]);
      EXPECT_TRUE(got.insert({std::min(a, j), std::max(a, j)}).second)
          << "pair listed twice: " << a << "," << j;
    }
  const auto want = brute_force(p, skin, b);
  EXPECT_EQ(got, want);
  int across = 0;  // pairs that meet only through a face: the case under test
  for (auto [i, j] : want)
    if ((p.position[j] - p.position[i]).norm() >= p.radius[i] + p.radius[j] + skin) ++across;
  EXPECT_GT(across, 0);

  // the slabs: a grid grain's partners are in its slab or the next one either way round the
  // period, so slabs of one colour (s mod 3) never write the same grain
  const std::size_t ns = nl.slab_count();
  std::vector<long> slab(p.size(), -1);
  for (std::size_t s = 0; s < ns; ++s)
    for (std::uint32_t q = nl.slab_start[s]; q < nl.slab_start[s + 1]; ++q)
      slab[nl.slab_rows[q]] = long(s);
  for (auto [i, j] : want) {
    if (nl.is_large(i) || nl.is_large(j)) continue;
    const long d = std::labs(slab[i] - slab[j]);
    EXPECT_TRUE(d <= 1 || d == long(ns) - 1) << "slabs " << slab[i] << " and " << slab[j];
    if (d > 1) {  // slabs meeting across a periodic face: their colours must differ
      EXPECT_EQ(ns % 3, 0u) << "slabs round a period must come in threes";
    }
  }
}

// Boxes of 2 (every cell its own neighbour both ways), 4 and 5 cells (slabs of unequal widths)
// and 7 cells along each axis: the cell is 2 r_max + skin = 6.5 mm.
INSTANTIATE_TEST_SUITE_P(Boxes, PeriodicList,
                         ::testing::Values(ListCase{{true, false, false}, 0.027, false, 1},
                                           ListCase{{true, true, false}, 0.033, false, 2},
                                           ListCase{{true, true, true}, 0.027, false, 2},
                                           ListCase{{true, true, true}, 0.0135, false, 1},
                                           ListCase{{true, true, true}, 0.046, true, 2},
                                           ListCase{{false, true, true}, 0.033, true, 1}));

// A simulation of these grains and walls, one material, the linear spring with tangential history
// and the sds rolling spring (k_n in N/m), initialized.
std::unique_ptr<Simulation> started(Particles p, std::vector<Wall> walls, const Material& m,
                                    double k_n, const SimulationSettings& st) {
  auto sim = std::make_unique<Simulation>(
      std::move(p), std::move(walls), std::vector<Material>{m},
      testing::contact(k_n, TangentialModel::kLinearHistory, RollingModel::kSds),
      std::vector<MaterialPairOverride>{}, st);
  sim->initialize();
  return sim;
}

// ---- a pair across a face --------------------------------------------------------------------

std::unique_ptr<Simulation> pair_sim(const Vec3& xa, const Vec3& xb, const Vec3& va, const Vec3& vb,
                                     const PeriodicBox& box) {
  Particles p;
  p.add(0, xa, va, Vec3(0, 0, 3), 1e-3, 2500, 0);
  p.add(1, xb, vb, Vec3(1, 0, 0), 1e-3, 2500, 0);
  SimulationSettings st = testing::settings(2e-7, Vec3::Zero(), 2e-4);
  st.box = box;
  return started(std::move(p), std::vector<Wall>{}, testing::material(0.5, 0.5, 0.5), 1e4, st);
}

TEST(Periodic, APairAcrossAFaceFeelsTheForceOfTheSamePairInsideTheBox) {
  const PeriodicBox box = box_of(true, false, false, Vec3(-0.01, 0, 0), Vec3(0.01, 0, 0));
  // grain 1 sits 1.9 mm beyond grain 0 along x and 0.2 mm up: across the face x = 0.01 it is at
  // x = -0.01 + 1.8 mm; inside the box the same pair straddles x = 0
  const Vec3 offset(1.9e-3, 0, 2e-4);
  const Vec3 va(0.02, 0.01, 0), vb(-0.03, 0, 0.01);
  auto across = pair_sim(Vec3(0.0099, 0, 0), Vec3(0.0099, 0, 0) + offset, va, vb, box);
  auto inside = pair_sim(Vec3(-0.001, 0, 0), Vec3(-0.001, 0, 0) + offset, va, vb, box);
  EXPECT_EQ(across->grains.image[1], Image(1, 0, 0));  // wrapped at the start
  EXPECT_NEAR(across->grains.position[1].x(), -0.0082, 1e-12);
  for (int s = 0; s <= 4000; ++s) {  // 0.8 ms: loading, sliding, unloading
    for (int g = 0; g < 2; ++g) {
      const Vec3 fa = across->grains.force[g], fi = inside->grains.force[g];
      ASSERT_LT((fa - fi).norm(), 1e-9 * std::max(1e-3, fi.norm()))
          << "step " << s << " grain " << g << ": " << fa.transpose() << " vs " << fi.transpose();
      ASSERT_LT((across->grains.torque[g] - inside->grains.torque[g]).norm(),
                1e-9 * std::max(1e-6, inside->grains.torque[g].norm()));
    }
    if (s == 0) {
      ASSERT_GT(across->grains.force[0].norm(), 0.5) << "the pair must be in contact";
    }
    across->step();
    inside->step();
  }
}

// ---- grains crossing a face ------------------------------------------------------------------

// Two grains, one resting on the other, sliding along a floor with friction at 0.3 m/s along x
// and 0.1 m/s along y under gravity (the floor's friction makes the lower one roll and shears
// their contact): in open space, or in a box periodic in x and y small enough that they cross
// its faces.
std::unique_ptr<Simulation> sliders(bool periodic, int threads = 1) {
  Particles p;
  // (overlaps of their weight on the spring: 2 m g / k_n with the floor, m g / k_n between them)
  p.add(0, Vec3(0.0085, 0.0095, 1e-3 - 2e-8), Vec3(0.3, 0.1, 0), Vec3::Zero(), 1e-3, 2500, 0);
  p.add(1, Vec3(0.0085, 0.0095, 3e-3 - 3e-8), Vec3(0.3, 0.1, 0), Vec3::Zero(), 1e-3, 2500, 0);
  SimulationSettings st = testing::settings(2e-7, Vec3(0, 0, -9.81), 2e-4, threads);
  if (periodic) st.box = box_of(true, true, false, Vec3::Zero(), Vec3(0.01, 0.01, 0));
  return started(std::move(p), std::vector<Wall>{testing::floor_plane()},
                 testing::material(0.5, 0.5, 0.5, 0.05), 1e4, st);
}

TEST(Periodic, GrainsCrossingAFaceKeepTheirMomentumAndContactHistory) {
  auto open = sliders(false);
  auto box = sliders(true);
  const PeriodicBox& b = box->settings().box;
  // 12 ms: each grain crosses the face x = 0.01 after ~5 ms and the face y = 0.01 after ~5 ms,
  // the upper one still resting on the lower (later it topples, an unstable motion that would
  // make round-off differences grow)
  const int steps = 60000;
  double max_spring = 0;
  for (int s = 0; s < steps; ++s) {
    open->step();
    box->step();
    for (int g = 0; g < 2; ++g) {
      const Vec3 u = b.unwrapped(box->grains.position[g], box->grains.image[g]);
      ASSERT_LT((u - open->grains.position[g]).norm(), 1e-12) << "step " << s << " grain " << g;
      ASSERT_LT((box->grains.velocity[g] - open->grains.velocity[g]).norm(), 1e-9);
      ASSERT_LT((box->grains.spin[g] - open->grains.spin[g]).norm(), 1e-6);
    }
    if (s % 1000 == 0) {
      // the pair's springs: the same history entry as in open space
      const auto& h = box->neighbours().history;
      const auto& h0 = open->neighbours().history;
      ASSERT_EQ(h.size(), h0.size()) << "step " << s;
      if (h.size() == 0) continue;
      const int t = h.layout().tangential;
      const Vec3 spring(h.at(0)[t], h.at(0)[t + 1], h.at(0)[t + 2]);
      const Vec3 spring0(h0.at(0)[t], h0.at(0)[t + 1], h0.at(0)[t + 2]);
      EXPECT_LT((spring - spring0).norm(), 1e-6 * std::max(spring0.norm(), 1e-9)) << "step " << s;
      if (box->grains.image[0] != Image::Zero() || box->grains.image[1] != Image::Zero())
        max_spring = std::max(max_spring, spring.norm());
    }
  }
  EXPECT_GT(max_spring, 1e-9) << "the pair's tangential spring must be loaded after a crossing";
  EXPECT_GE(box->grains.image[0].x(), 1);
  EXPECT_GE(box->grains.image[1].x(), 1);
  EXPECT_EQ(box->grains.image[0].y(), 1);
  EXPECT_EQ(box->grains.image[1].y(), 1);
  for (int g = 0; g < 2; ++g) {
    EXPECT_GE(box->grains.position[g].x(), b.lo.x() - 1e-4);
    EXPECT_LT(box->grains.position[g].x(), b.hi.x() + 1e-4);
  }
  // momentum, which friction with the floor slows the same way in both
  EXPECT_NEAR(box->grains.velocity[0].x() + box->grains.velocity[1].x(),
              open->grains.velocity[0].x() + open->grains.velocity[1].x(), 1e-12);
}

// ---- a periodic bed tiled n x n ---------------------------------------------------------------

// A random bed of 80 grains in a 2 cm x 2 cm periodic cell on a floor, dropped and left to
// collide for `steps`, then `tiles` x `tiles` copies of that state in a box that many times wider.
std::unique_ptr<Simulation> tiled_bed(int tiles, const Particles& cell, double L, int threads) {
  Particles p;
  std::int64_t id = 0;
  for (int a = 0; a < tiles; ++a)
    for (int c = 0; c < tiles; ++c)
      for (std::size_t i = 0; i < cell.size(); ++i) {
        p.add(id++, cell.position[i] + Vec3(a * L, c * L, 0), cell.velocity[i], cell.spin[i],
              cell.radius[i], 2500, 0);
      }
  SimulationSettings st = testing::settings(1e-5, Vec3(0, 0, -9.81), 2e-4, threads);
  st.box = box_of(true, true, false, Vec3::Zero(), Vec3(tiles * L, tiles * L, 0));
  return started(std::move(p), std::vector<Wall>{testing::floor_plane()},
                 testing::material(0.5, 0.5, 0.5, 0.1), 2e3, st);
}

Particles bed_cell(double L, double speed) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < 80; ++i) {  // a loose cubic fill, 4 x 4 x 5, jittered
    const Vec3 x(L / 4 * (i % 4 + 0.5), L / 4 * ((i / 4) % 4 + 0.5), 0.003 + 0.005 * (i / 16));
    p.add(i, x + 5e-4 * Vec3(u(rng) - 0.5, u(rng) - 0.5, 0),
          speed * Vec3(u(rng) - 0.5, u(rng) - 0.5, 0), Vec3::Zero(), 1.6e-3 + 4e-4 * u(rng), 2500,
          0);
  }
  return p;
}

TEST(Periodic, ABedTiledNByNHasTheSamePressurePerGrainOnItsFloor) {
  const double L = 0.02;
  auto one = tiled_bed(1, bed_cell(L, 0.1), L, 1);
  auto three = tiled_bed(3, bed_cell(L, 0.1), L, 2);
  // While the grains fall and first collide (the first 25 ms), the 3 x 3 bed's copies stay
  // copies: the same forces, summed in another order and from positions of other magnitudes.
  // Those round-off differences (1e-12 of an overlap's force) grow with each collision, as in
  // any granular gas, so the comparison is exact to 1e-6 only until the copies part (measured:
  // 1e-8 at 20 ms, 5e-6 at 27 ms); after that, the statement is statistical (below).
  double checked = 0;
  for (int s = 1; s <= 2500; ++s) {
    one->step();
    three->step();
    if (s % 100 != 0) continue;
    const double p1 = one->diagnostics().wall_force[0].z() / (L * L);
    const double p3 = three->diagnostics().wall_force[0].z() / (9 * L * L);
    ASSERT_NEAR(p3, p1, 1e-6 * std::abs(p1) + 1e-9) << "t = " << one->time() << " s";
    checked = std::max(checked, std::abs(p1));
  }
  EXPECT_GT(checked, 10) << "Pa: the grains must have reached the floor";
  // At rest (0.4 s) the floor carries the weight, m g / L^2 per unit area, in both: the periodic
  // bed has no walls to lean on. Mean over the last 0.1 s.
  double f1 = 0, f3 = 0;
  for (int s = 2501; s <= 40000; ++s) {
    one->step();
    three->step();
    if (s > 30000) {
      f1 -= one->diagnostics().wall_force[0].z() / 10000;
      f3 -= three->diagnostics().wall_force[0].z() / 10000;
    }
  }
  double weight = 0;
  for (double m : one->grains.mass) weight += m * 9.81;
  EXPECT_NEAR(f1, weight, 0.01 * weight);
  EXPECT_NEAR(f3 / 9, weight, 0.01 * weight);
  EXPECT_GT(one->diagnostics().contacts, 80) << "a bed, not a gas";
}

// ---- restart and threads ------------------------------------------------------------------------

void expect_bit_identical(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    ASSERT_EQ(a.position[i], b.position[i]) << "grain " << a.id[i];
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << "grain " << a.id[i];
    ASSERT_EQ(a.spin[i], b.spin[i]) << "grain " << a.id[i];
    ASSERT_EQ(a.image[i], b.image[i]) << "grain " << a.id[i];
  }
}

TEST(Periodic, OneAndTwoThreadsAndARestartAreBitIdentical) {
  const double L = 0.02;
  // 3 x 3 tiles of 2 cm: 9 cells of 6.5 mm along x and y (slabs of one colour meet only across
  // the face if the colouring is wrong); the grains fly about at up to 0.35 m/s, crossing faces
  auto runs = [&](int threads) { return tiled_bed(3, bed_cell(L, 0.5), L, threads); };
  auto a = runs(1), b = runs(2);
  for (int s = 0; s < 4000; ++s) {
    a->step();
    b->step();
  }
  expect_bit_identical(a->grains, b->grains);
  std::int64_t crossed = 0;
  for (const Image& im : a->grains.image) crossed += im.cwiseAbs().sum();
  EXPECT_GT(crossed, 0) << "some grains must have crossed a face";

  const auto path = std::filesystem::temp_directory_path() / "regolith_periodic_restart.h5";
  write_checkpoint(path, b->checkpoint("test"));
  auto resumed = runs(2);
  resumed->restore(read_checkpoint(path));
  std::filesystem::remove(path);
  for (int s = 0; s < 4000; ++s) {
    a->step();
    resumed->step();
  }
  expect_bit_identical(a->grains, resumed->grains);
}

// [periodic] follow: the box's bounds move with a body (Simulation::follow_body). A periodic
// bed has no origin, so the grains wrapped into a moved box are the same infinite bed: the 3 x 3
// tiled bed of grains flying about on their floor, under a ball that crosses it at 3 m/s high
// above (clear of the grains, so it may cross the faces), follows the run whose box stays put,
// unwrapped grain for grain, to round-off (the wrapped positions differ by whole periods, which
// changes the round-off of every difference taken from them).
TEST(Periodic, ABoxThatFollowsABodyLeavesTheGrainsWhereTheyWere) {
  const double L = 0.02, side = 3 * L;
  auto run = [&](bool follow) {
    Particles p;
    const Particles cell = bed_cell(L, 0.5);
    std::int64_t id = 0;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < cell.size(); ++i)
          p.add(id++, cell.position[i] + Vec3(a * L, c * L, 0), cell.velocity[i], cell.spin[i],
                cell.radius[i], 2500, 0);
    SimulationSettings st = testing::settings(1e-5, Vec3(0, 0, -9.81), 2e-4, 1);
    st.box = box_of(true, true, false, Vec3::Zero(), Vec3(side, side, 0));
    st.follow = follow ? 0 : -1;
    BodySpec b = testing::body("ball", 0.05, Vec3(0.5 * side, 0.5 * side, 0.2), 2e-6);
    b.velocity = Vec3(3.0, 1.5, 0.0);  // m/s: 6 cm along x in 2,000 steps, a box length
    const Wall w = testing::shell_wall("ball", 0, 0.01, b.com);
    auto sim = std::make_unique<Simulation>(
        std::move(p), std::vector<Wall>{testing::floor_plane(), w},
        std::vector<Material>{testing::material(0.5, 0.5, 0.5, 0.1)},
        testing::contact(2e3, TangentialModel::kLinearHistory, RollingModel::kSds),
        std::vector<MaterialPairOverride>{}, st);
    sim->attach_bodies(
        std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
    sim->initialize();
    return sim;
  };
  auto still = run(false), moving = run(true);
  double worst = 0;
  int moves = 0;
  double lo_before = moving->settings().box.lo.x();
  for (int s = 0; s < 2000; ++s) {
    still->step();
    moving->step();
    if (moving->settings().box.lo.x() != lo_before) ++moves;
    lo_before = moving->settings().box.lo.x();
    for (std::size_t i = 0; i < still->grains.size(); ++i) {
      const Vec3 a =
          still->settings().box.unwrapped(still->grains.position[i], still->grains.image[i]);
      const Vec3 b =
          moving->settings().box.unwrapped(moving->grains.position[i], moving->grains.image[i]);
      worst = std::max(worst, (a - b).norm());
    }
  }
  const PeriodicBox& box = moving->settings().box;
  const Vec3 c = moving->bodies()->com(0);
  std::printf(
      "the box moved %d times; its centre (%.4f, %.4f) m, the ball's (%.4f, %.4f) m; "
      "largest difference of an unwrapped centre %.3g m\n",
      moves, 0.5 * (box.lo.x() + box.hi.x()), 0.5 * (box.lo.y() + box.hi.y()), c.x(), c.y(), worst);
  // it moved each time the ball was an eighth of a length off centre: ~6 cm / 7.5 mm along x
  EXPECT_GE(moves, 7);
  EXPECT_LE(std::abs(c.x() - 0.5 * (box.lo.x() + box.hi.x())), side / 8 + 1e-3);
  EXPECT_LE(std::abs(c.y() - 0.5 * (box.lo.y() + box.hi.y())), side / 8 + 1e-3);
  EXPECT_NEAR(box.length(0), side, 1e-15);
  // the grains: the same motion (1e-9 m is 1e-6 of a radius; the forces differ in round-off)
  EXPECT_LT(worst, 1e-9);
  // and they live in the moved box (wrapped at its rebuilds: outside by at most half the skin)
  for (const Vec3& x : moving->grains.position) {
    ASSERT_GE(x.x(), box.lo.x() - 1e-4);
    ASSERT_LE(x.x(), box.hi.x() + 1e-4);
  }
}

}  // namespace
}  // namespace regolith
