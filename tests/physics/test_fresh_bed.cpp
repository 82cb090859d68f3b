// [periodic] fresh_bed (Simulation::keep_fresh_bed, refresh_bed): a body that hops a box length
// along a periodic patch comes down on fresh ground, the bed as it was at the start translated
// with the box that follows the body. A ball strikes a raft of grains on the floor of a 6 cm
// periodic patch and hops on: once it is a box length from where it last touched the raft and
// clear of it, the grains are the start's again, to round-off, the raft's disturbance gone; once
// a hop: the ball comes down on the fresh raft, hops again, and the raft is renewed again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "../support/harness.hpp"
#include "sim/checkpoint_state.hpp"

namespace regolith {
namespace {

using testing::contact;
using testing::material;
using testing::settings;

constexpr double L = 0.06, r = 5e-3, dt = 1e-5;

// The raft, the ball over it, the box following the ball, the bed kept at the start.
std::unique_ptr<Simulation> raft_and_ball() {
  const double g = 0.5;
  const double k = 1e4;
  Particles p;
  std::int64_t id = 0;
  const double rho = 2500, m = rho * 4.0 / 3.0 * kPi * r * r * r;
  for (int a = 0; a < 6; ++a)  // a raft of 6 x 6 touching grains, resting on the floor
    for (int c = 0; c < 6; ++c)
      p.add(id++, Vec3((a + 0.5) * 2 * r, (c + 0.5) * 2 * r, r - m * g / k), Vec3::Zero(),
            Vec3::Zero(), r, rho, 0);
  BodySpec b = testing::body("ball", 0.05, Vec3(0.025, 0.03, 0.04), 0.05 * 0.4 * 1e-4);
  b.velocity = Vec3(0.3, 0.0, -0.5);
  const Wall w = testing::shell_wall("ball", 0, 0.01, b.com);
  SimulationSettings st = settings(dt, Vec3(0, 0, -g), 1e-3);
  st.box.periodic = {true, true, false};
  st.box.lo = Vec3::Zero();
  st.box.hi = Vec3(L, L, 0);
  st.follow = 0;
  st.fresh_bed = true;
  auto sim = std::make_unique<Simulation>(p, std::vector<Wall>{testing::floor_plane(), w},
                                          std::vector<Material>{material(0.8, 1.0, 0.3)},
                                          contact(k), std::vector<MaterialPairOverride>{}, st);
  sim->attach_bodies(
      std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
  sim->initialize();
  sim->keep_fresh_bed();
  return sim;
}

TEST(FreshBed, AHopOfABoxLengthRenewsTheBedUnderTheBody) {
  auto owned = raft_and_ball();
  Simulation& sim = *owned;
  const std::vector<Vec3> start = sim.grains.position, start_v = sim.grains.velocity;
  const Vec3 start_lo = sim.settings().box.lo;
  // the grains' displacement from the start, the box's move taken out, to the nearest image
  const auto moved = [&](std::size_t i) {
    const PeriodicBox& box = sim.settings().box;
    Vec3 d = sim.grains.position[i] - (start[i] + (box.lo - start_lo));
    for (int a = 0; a < 2; ++a) d[a] -= L * std::round(d[a] / L);
    return d.norm();
  };
  Vec3 touch = Vec3::Constant(NAN);
  double stirred = 0;
  int renewal_checks = 0;
  bool touched_since = true;  // the ball touched the raft since the last renewal
  for (int s = 0; s < 200000 && sim.time() < 2.0; ++s) {
    const std::int64_t before = sim.bed_refreshes();
    const Vec3 c = sim.bodies()->com(0);
    sim.step();
    if (sim.bed_refreshes() != before) {
      ++renewal_checks;
      EXPECT_TRUE(touched_since) << "a renewal without a touch since the last";
      touched_since = false;
      // renewed at the step's start: a box length from the last touch, and clear of the raft
      const double d = std::hypot(c.x() - touch.x(), c.y() - touch.y());
      std::printf(
          "renewed at t = %.5f s: the ball %.5f m from its last touch, at z = %.4f m; the "
          "raft had been stirred by up to %.3g m\n",
          sim.time(), d, c.z(), stirred);
      EXPECT_GE(d, L);
      EXPECT_LT(d, L + 2 * 0.5 * dt);
      EXPECT_GT(c.z() - 0.01 - 2 * r, 1e-3 + 2 * r);
      EXPECT_GT(stirred, 1e-4) << "the strike must have moved the raft";
      // the start's raft, moved with the box (then one step on, at rest: unchanged to 1e-9 m)
      double worst = 0;
      for (std::size_t i = 0; i < sim.grains.size(); ++i) worst = std::max(worst, moved(i));
      EXPECT_LT(worst, 1e-9);
      for (std::size_t i = 0; i < sim.grains.size(); ++i)
        ASSERT_LT((sim.grains.velocity[i] - start_v[i]).norm(), 1e-6);
      stirred = 0;
    }
    if (sim.diagnostics().body_contacts[0] > 0) {
      touch = sim.bodies()->com(0);
      touched_since = true;
    }
    for (std::size_t i = 0; i < sim.grains.size(); ++i) stirred = std::max(stirred, moved(i));
  }
  // two hops in 2 s (the first ~1.3 s and ~0.4 m, 7 box lengths), one renewal each
  EXPECT_EQ(sim.bed_refreshes(), 2);
  EXPECT_EQ(renewal_checks, 2);
}

// A restart between the renewals (the state of the hop: where the ball last touched, the
// renewals so far, the box's bounds) goes on as the straight run, bit for bit.
TEST(FreshBed, ARestartBetweenRenewalsIsBitIdentical) {
  auto straight = raft_and_ball(), first = raft_and_ball();
  while (first->time() < 0.8) first->step();  // after the first renewal, before the second
  ASSERT_EQ(first->bed_refreshes(), 1);
  const auto path = std::filesystem::temp_directory_path() / "regolith_fresh_bed_restart.h5";
  write_checkpoint(path, first->checkpoint("test"));
  auto resumed = raft_and_ball();
  resumed->restore(read_checkpoint(path));
  std::filesystem::remove(path);
  while (straight->step_index() < first->step_index()) straight->step();
  for (int s = 0; s < 120000; ++s) {
    straight->step();
    resumed->step();
  }
  EXPECT_EQ(straight->bed_refreshes(), 2);
  EXPECT_EQ(resumed->bed_refreshes(), 2);
  EXPECT_EQ(straight->bodies()->com(0), resumed->bodies()->com(0));
  testing::expect_grains_bit_identical(straight->grains, resumed->grains);
}

}  // namespace
}  // namespace regolith
