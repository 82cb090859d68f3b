// A restart from a checkpoint continues bit-identically to the uninterrupted run, the same run
// twice is bit-identical, and so are runs on 1, 2, 3 and 4 threads (determinism independent of
// the thread count, as the slab colours of the pair pass and the fixed chunks of the wall passes
// make it).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "../support/harness.hpp"
#include "io/checkpoint.hpp"
#include "sim/recorders.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {
namespace {

// With `body`: a meshed 8 mm cube on a Bullet body falls into the grains, held by a prismatic
// joint to the world along z with a weak spring (its state must come back from the checkpoint).
// With `intruder`: a grain 4.3x the median radius (kept out of the grid: it owns all its pairs).
// With `brim` (and `body`): two rectangles of the body meeting at an edge, a brim sticking out
// from a side of the cube just above its bottom and a rim up from the brim's edge, which act as
// one surface (a wall group).
// With `resort_every` > 0, the grains are re-sorted into memory order every so many steps.
std::unique_ptr<Simulation> make(int threads, bool body = false, bool intruder = false,
                                 bool rebuild_every_step = false, bool brim = false,
                                 std::int64_t resort_every = 0) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x(0.003 + 0.0035 * (i % 8), 0.003 + 0.0035 * ((i / 8) % 8),
                 0.002 + 0.0035 * (i / 64));
    p.add(i, x, Vec3(u(rng) - 0.5, u(rng) - 0.5, -u(rng)) * 0.1, Vec3::Zero(),
          1.3e-3 + 2e-4 * u(rng), 2500, 0);
  }
  if (intruder)
    p.add(400, Vec3(0.008, 0.023, 0.043), Vec3(0, 0, -0.4), Vec3(0, 20, 0), 0.006, 2500, 0);
  std::vector<Wall> walls = {testing::floor_plane()};
  Wall side;
  side.name = "side";
  side.shape = WallShape::kAxisymmetric;
  side.origin0 = Vec3(0.015, 0.015, 0);
  side.rho0 = side.rho1 = 0.02;
  side.z1 = 0.05;
  side.side = WallSide::kInner;
  side.motion.kind = MotionKind::kOscillation;  // a shaking container
  side.motion.amplitude = 1e-3;
  side.motion.angular_frequency = 60;
  walls.push_back(side);
  BodySpec cube;
  std::vector<JointSpec> joints;
  if (body) {
    const TriangleMesh mesh =
        load_mesh(std::filesystem::path(REGOLITH_SOURCE_DIR) / "geometry" / "unit_cube.obj", 0.008);
    const MassProperties mp = mass_properties(mesh, 3000);
    Wall w;
    w.name = "cube";
    w.shape = WallShape::kMesh;
    w.mesh = build_mesh_geometry(mesh);
    w.origin0 = Vec3(0.015, 0.015, 0.03);
    w.body = 0;
    walls.push_back(w);
    if (brim) {
      Wall r;
      r.shape = WallShape::kRectangle;
      r.body = 0;
      r.name = "brim";
      r.origin0 = Vec3(0.021, 0.015, 0.0265);
      r.frame0 = Mat3::Identity();  // normal +z
      r.half_length_1 = 0.002;
      r.half_length_2 = 0.004;
      walls.push_back(r);
      r.name = "rim";
      r.origin0 = Vec3(0.023, 0.015, 0.0295);
      r.frame0.col(0) = Vec3::UnitY();
      r.frame0.col(1) = Vec3::UnitZ();
      r.frame0.col(2) = Vec3::UnitX();  // normal +x
      r.half_length_1 = 0.004;
      r.half_length_2 = 0.003;
      walls.push_back(r);
    }
    cube.name = "cube";
    cube.mass = mp.mass;
    cube.com = w.origin0 + mp.centre_of_mass;
    cube.inertia = mp.inertia_about_com;
    cube.velocity = Vec3(0.05, 0, -0.5);
    cube.spin = Vec3(3, -2, 1);
    JointSpec j;
    j.kind = JointKind::kPrismatic;
    j.body_b = 0;
    j.anchor = cube.com;
    j.axis = Vec3::UnitZ();
    j.lower = -0.05;
    j.upper = 0.0;
    j.law.stiffness = 1.0;
    joints.push_back(j);
  }
  Material m = testing::material(0.5, 0.5, 0.6, 0.1);
  m.friction_twisting = 0.05;
  auto sim = std::make_unique<Simulation>(p, walls, std::vector<Material>{m},
                                          testing::contact(2e3, TangentialModel::kLinearHistory,
                                                           RollingModel::kSds, TwistingModel::kSds),
                                          std::vector<MaterialPairOverride>{}, [&] {
                                            SimulationSettings st = testing::settings(
                                                2e-5, Vec3(0, 0, -9.81), 3e-4, threads);
                                            st.rebuild_every_step = rebuild_every_step;
                                            st.resort_every = resort_every;
                                            return st;
                                          }());
  if (body) sim->attach_bodies(std::make_unique<RigidBodies>(std::vector<BodySpec>{cube}, joints));
  sim->initialize();
  return sim;
}

class Restart : public ::testing::TestWithParam<int> {};

TEST_P(Restart, BitIdenticalToUninterruptedRun) {
  const int threads = GetParam();
  const int n = 1500;
  auto straight = make(threads);
  for (int s = 0; s < 2 * n; ++s) straight->step();
  ASSERT_GT(straight->neighbours().rebuilds, 3) << "the lists must be rebuilt along the way";

  auto first = make(threads);
  for (int s = 0; s < n; ++s) first->step();
  // one file per test and thread count: ctest runs the instances side by side
  const auto path = std::filesystem::temp_directory_path() /
                    ("regolith_restart_test_" + std::to_string(threads) + ".h5");
  write_checkpoint(path, first->checkpoint("test"));
  first.reset();

  auto resumed = make(threads);
  resumed->restore(read_checkpoint(path));
  EXPECT_EQ(resumed->step_index(), n);
  for (int s = 0; s < n; ++s) resumed->step();
  testing::expect_grains_bit_identical(straight->grains, resumed->grains);
  EXPECT_EQ(straight->time(), resumed->time());
  std::filesystem::remove(path);
}

TEST_P(Restart, BitIdenticalWithMeshBodyAndJoint) {
  const int threads = GetParam();
  const int n = 1500;  // the cube reaches the grains after ~1000 steps
  auto straight = make(threads, true);
  std::int64_t mesh_contacts = 0;
  for (int s = 0; s < 2 * n; ++s) {
    straight->step();
    if (s >= n) mesh_contacts += straight->diagnostics().wall_contacts;
  }
  ASSERT_GT(mesh_contacts, 100) << "the cube must touch grains after the restart point";

  auto first = make(threads, true);
  for (int s = 0; s < n; ++s) first->step();
  const auto path = std::filesystem::temp_directory_path() /
                    ("regolith_restart_body_test_" + std::to_string(threads) + ".h5");
  write_checkpoint(path, first->checkpoint("test"));
  first.reset();

  auto resumed = make(threads, true);
  resumed->restore(read_checkpoint(path));
  for (int s = 0; s < n; ++s) resumed->step();
  testing::expect_grains_bit_identical(straight->grains, resumed->grains);
  const BodyState a = straight->bodies()->state(0), b = resumed->bodies()->state(0);
  EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.basis.data(), b.basis.data(), sizeof(Mat3)), 0);
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
  std::filesystem::remove(path);
}

// Every part of the state through one file: grains, pair list, the wall lists, the cube's mesh
// list, the brim's group list, the body and its joint.
TEST_P(Restart, BitIdenticalWithMeshBodyJointAndWallGroup) {
  const int threads = GetParam();
  const int n = 1500;
  auto straight = make(threads, true, false, false, true);
  for (int s = 0; s < 2 * n; ++s) straight->step();

  auto first = make(threads, true, false, false, true);
  for (int s = 0; s < n; ++s) first->step();
  const CheckpointState state = first->checkpoint("test");
  ASSERT_EQ(state.meshes.size(), 1u);
  ASSERT_EQ(state.groups.size(), 1u);
  EXPECT_EQ(state.groups[0].name, "brim");
  ASSERT_GT(state.groups[0].state.grain.size(), 0u) << "grains must be near the brim";
  ASSERT_GT(state.meshes[0].state.grain.size(), 0u) << "grains must be near the cube";
  ASSERT_EQ(state.bodies.size(), 1u);
  ASSERT_EQ(state.joints.size(), 1u);
  const auto path = std::filesystem::temp_directory_path() /
                    ("regolith_restart_group_test_" + std::to_string(threads) + ".h5");
  write_checkpoint(path, state);
  first.reset();

  auto resumed = make(threads, true, false, false, true);
  resumed->restore(read_checkpoint(path));
  for (int s = 0; s < n; ++s) resumed->step();
  testing::expect_grains_bit_identical(straight->grains, resumed->grains);
  const BodyState a = straight->bodies()->state(0), b = resumed->bodies()->state(0);
  EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.basis.data(), b.basis.data(), sizeof(Mat3)), 0);
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(straight->bodies()->hard_stops(), resumed->bodies()->hard_stops());
  std::filesystem::remove(path);
}

TEST_P(Restart, SameRunTwiceIsBitIdentical) {
  auto a = make(GetParam());
  auto b = make(GetParam());
  for (int s = 0; s < 1000; ++s) {
    a->step();
    b->step();
  }
  testing::expect_grains_bit_identical(a->grains, b->grains);
}

// A checkpoint between re-sorts holds the grains in the slot order of the last one (and the
// lists in it); the resumed run re-sorts where the uninterrupted one does and matches it bit for
// bit, slot for slot, with a meshed body on a joint and an intruder.
TEST_P(Restart, BitIdenticalAcrossResorts) {
  const int threads = GetParam();
  const int n = 1500, every = 200;  // the checkpoint falls between two re-sorts
  auto straight = make(threads, true, true, false, false, every);
  for (int s = 0; s < 2 * n; ++s) straight->step();

  auto first = make(threads, true, true, false, false, every);
  for (int s = 0; s < n; ++s) first->step();
  ASSERT_GT(first->resorts(), 2) << "re-sorted before the checkpoint";
  const std::int64_t before = first->resorts();
  const auto path = std::filesystem::temp_directory_path() /
                    ("regolith_restart_resort_test_" + std::to_string(threads) + ".h5");
  write_checkpoint(path, first->checkpoint("test"));
  first.reset();

  auto resumed = make(threads, true, true, false, false, every);
  resumed->restore(read_checkpoint(path));
  for (int s = 0; s < n; ++s) resumed->step();
  ASSERT_GT(straight->resorts(), before + 2) << "and after it";
  EXPECT_EQ(straight->grains.id, resumed->grains.id);
  testing::expect_grains_bit_identical(straight->grains, resumed->grains);
  const BodyState a = straight->bodies()->state(0), b = resumed->bodies()->state(0);
  EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Threads, Restart, ::testing::Values(1, 2));

// Grains falling into a shaken container, a meshed cube on a joint and a large intruder: the
// state after 3000 steps (lists rebuilt along the way) is the same to the bit on any number of
// threads, grains and body alike.
TEST(Determinism, BitIdenticalForAnyThreadCount) {
  const int n = 3000;
  std::vector<std::unique_ptr<Simulation>> runs;
  for (const int threads : {1, 2, 3, 4}) {
    runs.push_back(make(threads, true, true));
    for (int s = 0; s < n; ++s) runs.back()->step();
  }
  ASSERT_GT(runs[0]->neighbours().rebuilds, 3);
  ASSERT_GT(runs[0]->neighbours().slab_count(), 3u) << "more slabs than colours";
  for (std::size_t k = 1; k < runs.size(); ++k) {
    SCOPED_TRACE(k + 1);
    testing::expect_grains_bit_identical(runs[0]->grains, runs[k]->grains);
    const BodyState a = runs[0]->bodies()->state(0), b = runs[k]->bodies()->state(0);
    EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
  }
  // the intruder did reach the grains
  EXPECT_LT(runs[0]->grains.position[400].z(), 0.03);
}

// A run whose thread count changes between steps (the governor of simulation.adapt_threads,
// probing every step: 4, 2, 1, 4, ... threads) is the run on one thread, to the bit.
TEST(Determinism, ThreadCountChangingBetweenStepsIsBitIdentical) {
  const int n = 1500;
  auto fixed = make(1, true, true);
  auto changing = make(4, true, true);
  ThreadGovernor::Config c;
  c.adapt = true;
  c.first_probe = 1;
  c.period = 1;
  c.window = 1;
  changing->set_thread_governor(c);
  for (int s = 0; s < n; ++s) {
    fixed->step();
    changing->step();
  }
  // each probe runs one step on each count, then one on the fastest: every count at least a
  // quarter of the steps, less the first
  const auto& on = changing->governor().steps_on();
  EXPECT_GE(on[1], (n - 1) / 4);
  EXPECT_GE(on[2], (n - 1) / 4);
  EXPECT_GE(on[4], (n - 1) / 4);
  EXPECT_EQ(on[1] + on[2] + on[4], n);
  testing::expect_grains_bit_identical(fixed->grains, changing->grains);
  const BodyState a = fixed->bodies()->state(0), b = changing->bodies()->state(0);
  EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
}

// The same with the grains re-sorted every 100 steps: the permutation depends on the positions
// alone, so every thread count sorts alike and stays bit-identical, slot for slot.
TEST(Determinism, BitIdenticalForAnyThreadCountAcrossResorts) {
  const int n = 2000;
  std::vector<std::unique_ptr<Simulation>> runs;
  for (const int threads : {1, 2, 4}) {
    runs.push_back(make(threads, true, true, false, false, 100));
    for (int s = 0; s < n; ++s) runs.back()->step();
  }
  ASSERT_GT(runs[0]->resorts(), 10);
  ASSERT_GT(runs[0]->neighbours().slab_count(), 3u) << "more slabs than colours";
  for (std::size_t k = 1; k < runs.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(runs[0]->resorts(), runs[k]->resorts());
    EXPECT_EQ(runs[0]->grains.id, runs[k]->grains.id);
    testing::expect_grains_bit_identical(runs[0]->grains, runs[k]->grains);
    const BodyState a = runs[0]->bodies()->state(0), b = runs[k]->bodies()->state(0);
    EXPECT_EQ(std::memcmp(a.com.data(), b.com.data(), sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), sizeof(Vec3)), 0);
  }
}

}  // namespace
}  // namespace regolith

namespace regolith {
namespace {

// The Verlet skin never misses a contact: lists rebuilt only when the skin may have closed give
// the trajectory of lists rebuilt every step, to round-off (the lists' contents and so the order
// of the sums differ), with a shaken container, a body on a joint moving into the grains and an
// intruder (in the grains after ~2000 steps). The runs agree to the bit until the intruder
// strikes; from there round-off grows smoothly, as chaos amplifies it (measured: 5e-16 m at step
// 2000, 2e-14 at 2250, 4e-12 at 2500, 7e-10 at 2750), so the comparison stops at 2400 steps;
// a missed contact would move a grain by a jump of the order of its overlap, ~1e-5 m.
TEST(Lists, LazyRebuildGivesTheTrajectoryOfRebuildingEveryStep) {
  auto lazy = make(1, true, true, false), eager = make(1, true, true, true);
  double worst = 0;
  for (int s = 0; s < 2400; ++s) {
    lazy->step();
    eager->step();
    for (std::size_t i = 0; i < lazy->grains.size(); ++i)
      worst = std::max(worst, (lazy->grains.position[i] - eager->grains.position[i]).norm());
  }
  std::printf("lazy lists (%lld rebuilds) vs every step (%lld): max position difference %.3e m\n",
              static_cast<long long>(lazy->neighbours().rebuilds),
              static_cast<long long>(eager->neighbours().rebuilds), worst);
  ASSERT_LT(lazy->neighbours().rebuilds, 400) << "the lazy run must rebuild rarely";
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT((lazy->bodies()->com(0) - eager->bodies()->com(0)).norm(), 1e-9);
  EXPECT_LT(lazy->grains.position[400].z(), 0.0305) << "the intruder reached the grains";
}

}  // namespace
}  // namespace regolith

namespace regolith {
namespace {

// Re-sorting changes the slots and the order of each grain's force sums, nothing else: a run
// re-sorted every 3 steps (in effect after each of the list's rebuilds: in between the order is
// kept) follows the trajectory of one never re-sorted, grain by grain (by id), to round-off. It
// is not bit-identical: once a grain has several contacts their sum is taken in another order.
// Round-off then grows as the piling, shaken grains amplify it. Measured (max over grains and
// steps so far): 0 to step 1000 (grains falling, one contact at a time), 1.3e-16 m at 1250,
// 2.3e-15 at 1500, 5.9e-13 at 1750 (2.3e-10 at 2000, as the intruder strikes), hence 1e-10 at
// 1750 steps. A spring carried with the wrong sign when a pair's owner
// changes (as sort_spatially did before) moves grains by 3e-6 m by step 750 and 7e-4 m by 1750.
TEST(Resort, TrajectoryPerIdIsThatOfARunNeverResorted) {
  auto sorted = make(1, true, true, false, false, 3), plain = make(1, true, true, false, false, 0);
  double worst = 0;
  std::size_t moved = 0;
  for (int s = 1; s <= 1750; ++s) {
    sorted->step();
    plain->step();
    for (std::size_t i = 0; i < plain->grains.size(); ++i) {
      const std::size_t k = sorted->slot_of(plain->grains.id[i]);
      worst = std::max(worst, (sorted->grains.position[k] - plain->grains.position[i]).norm());
    }
    if (s % 250 == 0) std::printf("step %d: max position difference %.3e m\n", s, worst);
  }
  for (std::size_t i = 0; i < plain->grains.size(); ++i)
    moved += sorted->grains.id[i] != std::int64_t(i);
  std::printf("%lld re-sorts, %zu of %zu grains in another slot\n",
              static_cast<long long>(sorted->resorts()), moved, plain->grains.size());
  ASSERT_GT(sorted->resorts(), 100);
  ASSERT_GT(moved, plain->grains.size() / 4) << "the re-sorts did move grains";
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT((sorted->bodies()->com(0) - plain->bodies()->com(0)).norm(), 1e-10);
}

// A grain probe names its grain by id: across re-sorts it reads the grain it was given (the
// intruder, id 400), wherever its slot, as the run never re-sorted reads it in slot 400.
TEST(Resort, ProbeFollowsItsGrain) {
  auto sorted = make(1, false, true, false, false, 3),
       plain = make(1, false, true, false, false, 0);
  const TimeSeries series(*sorted, {PenetrationProbe{"intruder", 400, -1, 0.03}});
  std::size_t at = 0;  // the first number of probe_position/intruder in a row
  for (const TimeSeriesColumn& c : series.columns()) {
    if (c.name == "probe_position/intruder") break;
    at += std::size_t(c.width);
  }
  std::set<std::size_t> slots;
  double worst = 0;
  for (int s = 0; s < 600; ++s) {
    sorted->step();
    plain->step();
    const std::vector<double> row = series.row();
    const Vec3 probe(row[at], row[at + 1], row[at + 2]);
    const std::size_t k = sorted->slot_of(400);
    slots.insert(k);
    ASSERT_EQ(sorted->grains.id[k], 400);
    ASSERT_EQ(probe, sorted->grains.position[k]);
    worst = std::max(worst, (probe - plain->grains.position[400]).norm());
  }
  EXPECT_GT(slots.size(), 1u) << "the intruder changed slots";
  EXPECT_LT(worst, 1e-12);  // the same grain, to round-off (previous test)
}

}  // namespace
}  // namespace regolith
