// The ballistic skip (simulation.ballistic_skip, Simulation::ballistic_clear): while the grains
// are at rest and every body is clear of them, a step moves the bodies alone. A shell body
// flies at grains at rest (no gravity, so they stay exactly at rest) and strikes one: with the
// skip on, the steps before it comes near are skipped, and its whole trajectory, through the
// impact, is that of the run without the skip, bit for bit; the struck grain's too.
//
// Grains in flight (faster than the skip's bound, touching nothing) fly on through a skip: a
// grain thrown up from a bed of fixed grains under gravity flies its arc, the bed and a distant
// body waiting or flying alike, and its arc, its landing on the bed and the body's flight are
// those of the run without the skip, bit for bit, through a restart in the middle of a skip.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "../support/harness.hpp"
#include "sim/checkpoint_state.hpp"

namespace regolith {
namespace {

using testing::contact;
using testing::material;
using testing::settings;

struct Flight {
  std::vector<Vec3> body, grain;  // positions after each step (m)
  std::int64_t skipped = 0;
};

Flight fly(bool skip) {
  const double r = 5e-3, dt = 1e-5;
  Particles p;
  for (int k = 0; k < 3; ++k)  // three grains at rest, 3 cm apart
    p.add(k, Vec3(0.03 * (k - 1), 0, 0), Vec3::Zero(), Vec3::Zero(), r, 2500, 0);
  BodySpec b = testing::body("ball", 0.05, Vec3(0, 0, 0.08), 0.05 * 0.4 * 0.02 * 0.02);
  b.velocity = Vec3(0, 0, -0.5);  // m/s: strikes the middle grain after ~0.11 s
  const Wall w = testing::shell_wall("ball", 0, 0.02, b.com);
  SimulationSettings st = settings(dt, Vec3::Zero(), 1e-3);
  st.ballistic_skip = skip;
  Simulation sim(p, {w}, {material(0.5, 1.0, 0.3)}, contact(1e4), {}, st);
  sim.attach_bodies(
      std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
  sim.initialize();
  Flight f;
  for (int k = 0; k < 15000; ++k) {
    sim.step();
    f.body.push_back(sim.bodies()->com(0));
    f.grain.push_back(sim.grains.position[sim.slot_of(1)]);
  }
  f.skipped = sim.skipped_steps();
  return f;
}

TEST(BallisticSkip, SkippedStepsLeaveTheTrajectoryBitForBit) {
  const Flight full = fly(false), skipped = fly(true);
  std::printf("skipped %lld of %zu steps; ball ends at z = %.9f m, struck grain at z = %.9f m\n",
              static_cast<long long>(skipped.skipped), skipped.body.size(), skipped.body.back().z(),
              skipped.grain.back().z());
  EXPECT_EQ(full.skipped, 0);
  // skipped until the ball is within the skin and a grain diameter of the grains: 0.088 s
  EXPECT_GT(skipped.skipped, 8700);
  EXPECT_LT(skipped.skipped, 8900);
  // it struck the grain (the grain moved down), and everything matches bit for bit
  EXPECT_LT(full.grain.back().z(), -1e-3);
  for (std::size_t k = 0; k < full.body.size(); ++k) {
    ASSERT_EQ(full.body[k], skipped.body[k]) << "step " << k + 1;
    ASSERT_EQ(full.grain[k], skipped.grain[k]) << "step " << k + 1;
  }
}

// Three fixed grains 1 cm apart at z = 0 (the bed), a grain thrown up at 0.3 m/s from 3 cm
// above the middle one under g = 1 m/s^2 (it lands on it 0.66 s later and bounces), and a shell
// body 1 m away, falling alongside.
std::unique_ptr<Simulation> thrown(bool skip) {
  const double r = 5e-3, dt = 1e-5;
  Particles p;
  for (int k = 0; k < 3; ++k) {
    p.add(k, Vec3(0.01 * (k - 1), 0, 0), Vec3::Zero(), Vec3::Zero(), r, 2500, 0);
    p.fix(std::size_t(k));
  }
  p.add(3, Vec3(0, 0, 0.03), Vec3(0.001, 0, 0.3), Vec3::Zero(), r, 2500, 0);
  BodySpec b = testing::body("ball", 0.05, Vec3(1.0, 0, 0.2), 0.05 * 0.4 * 0.02 * 0.02);
  b.velocity = Vec3(0, 0.01, 0.1);
  const Wall w = testing::shell_wall("ball", 0, 0.02, b.com);
  SimulationSettings st = settings(dt, Vec3(0, 0, -1.0), 1e-3);
  st.ballistic_skip = skip;
  auto sim = std::make_unique<Simulation>(p, std::vector<Wall>{w},
                                          std::vector<Material>{material(0.5, 1.0, 0.3)},
                                          contact(1e4), std::vector<MaterialPairOverride>{}, st);
  sim->attach_bodies(
      std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
  sim->initialize();
  return sim;
}

TEST(BallisticSkip, GrainsInFlightFlyOnThroughTheSkipBitForBit) {
  auto full = thrown(false), skipped = thrown(true), resumed = thrown(true);
  const std::size_t flier = full->slot_of(3);
  double top = 0, low_after_top = 1;
  std::int64_t skipped_mid = -1;
  int checkpoint_step = -1;
  const auto path = std::filesystem::temp_directory_path() / "regolith_flier_restart.h5";
  for (int k = 0; k < 80000; ++k) {  // 0.8 s: up, down onto the bed (at ~0.66 s), and off it
    full->step();
    skipped->step();
    const Vec3 x = full->grains.position[flier];
    top = std::max(top, x.z());
    if (top > x.z() + 1e-3) low_after_top = std::min(low_after_top, x.z());
    if (k >= 30000 && skipped_mid < 0 && skipped->flier_count() == 1) {
      // near the top of the arc, a skip under way with its flier
      skipped_mid = skipped->skipped_steps();
      checkpoint_step = k + 1;
      write_checkpoint(path, skipped->checkpoint("test"));
    }
    ASSERT_EQ(full->grains.position[flier], skipped->grains.position[flier]) << "step " << k + 1;
    ASSERT_EQ(full->grains.velocity[flier], skipped->grains.velocity[flier]) << "step " << k + 1;
    ASSERT_EQ(full->bodies()->com(0), skipped->bodies()->com(0)) << "step " << k + 1;
  }
  std::printf(
      "skipped %lld of 80000 steps (%lld by step %d); the thrown grain rose to z = %.6f m\n",
      static_cast<long long>(skipped->skipped_steps()), static_cast<long long>(skipped_mid),
      checkpoint_step, top);
  // it rose by v^2 / 2g = 45 mm (the leapfrog's arc is exact under constant gravity to round-off)
  EXPECT_NEAR(top - 0.03, 0.3 * 0.3 / 2.0, 1e-5);
  // it came down onto the middle grain (centres 2r apart at the deepest) and bounced off
  EXPECT_LT(low_after_top, 0.0101);
  EXPECT_GT(full->grains.velocity[flier].z(), 0.0);
  EXPECT_EQ(full->skipped_steps(), 0);
  // the flight is skipped but for the steps that rebuild its list (every half skin of its
  // motion: 0.5 mm at up to 0.3 m/s) and those that wait for the search (every 16th step)
  ASSERT_GE(checkpoint_step, 30001) << "no skip under way after step 30000";
  EXPECT_GT(skipped_mid, 0.8 * checkpoint_step);
  // the restart goes on with the skip under way: the same arc, landing and flight to the bit
  resumed->restore(read_checkpoint(path));
  std::filesystem::remove(path);
  EXPECT_EQ(resumed->flier_count(), 1u);
  auto again = thrown(false);
  for (int k = 0; k < checkpoint_step; ++k) again->step();
  for (int k = checkpoint_step; k < 80000; ++k) {
    again->step();
    resumed->step();
  }
  EXPECT_EQ(again->grains.position[flier], resumed->grains.position[flier]);
  EXPECT_EQ(again->grains.velocity[flier], resumed->grains.velocity[flier]);
  EXPECT_EQ(again->bodies()->com(0), resumed->bodies()->com(0));
  EXPECT_EQ(resumed->skipped_steps() + skipped_mid, skipped->skipped_steps());
}

// A body that flies on beside a periodic box is over the images of the grains in it. A ball
// flies down and along x at 1.13 m/s onto a grain in flight, on a patch whose box follows the
// ball (at full steps only: a skipped step does not move it): it strikes the grain's fifth image.
// The skip must end when the ball nears that image (the full step then moves the box to the ball
// and wraps the grain under it), so the strike is the one of the run without the skip.
TEST(BallisticSkip, AFlierNearABodyThroughAPeriodicImageEndsTheSkip) {
  const double L = 0.06;
  struct Meeting {
    Vec3 flier_velocity;  // m/s, after the strike
    double max_overlap = 0;
    std::int64_t skipped = 0, contact_steps = 0;
  };
  auto meet = [&](bool skip) {
    Particles p;
    p.add(0, Vec3(0.03, 0.03, -0.2), Vec3::Zero(), Vec3::Zero(), 5e-3, 2500, 0);  // the bed
    p.fix(0);
    // a grain in flight, so slow (1.5 mm/s) that its list is not rebuilt before the strike: the
    // box does not move while the ball flies on
    p.add(1, Vec3(0.03, 0.03, 0.05), Vec3(0, 0, 0.0015), Vec3::Zero(), 5e-3, 2500, 0);
    BodySpec b = testing::body("ball", 0.05, Vec3(0.03, 0.03, 0.2), 2e-6);
    b.velocity = Vec3(5 * L / 0.2692, 0, -0.5);  // over the 5th image when it reaches the grain
    const Wall w = testing::shell_wall("ball", 0, 0.01, b.com);
    SimulationSettings st = settings(1e-5, Vec3::Zero(), 1e-3);
    st.box.periodic = {true, true, false};
    st.box.hi = Vec3(L, L, 0);
    st.ballistic_skip = skip;
    st.follow = 0;
    Simulation sim(p, {w}, {material(0.5, 1.0, 0.3)}, contact(1e4), {}, st);
    sim.attach_bodies(
        std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
    sim.initialize();
    Meeting m;
    for (int k = 0; k < 40000; ++k) {  // 0.4 s: the ball comes down 0.2 m and strikes the grain
      sim.step();
      m.max_overlap = std::max(m.max_overlap, sim.diagnostics().max_overlap_ratio);
      if (sim.diagnostics().body_contacts[0] > 0) ++m.contact_steps;
    }
    m.flier_velocity = sim.grains.velocity[sim.slot_of(1)];
    m.skipped = sim.skipped_steps();
    return m;
  };
  const Meeting full = meet(false), skipped = meet(true);
  std::printf(
      "without the skip: %lld steps in contact, the grain's velocity after (%.9f, %.9f) "
      "m/s; with it: %lld skipped, %lld in contact, (%.9f, %.9f) m/s\n",
      static_cast<long long>(full.contact_steps), full.flier_velocity.x(), full.flier_velocity.z(),
      static_cast<long long>(skipped.skipped), static_cast<long long>(skipped.contact_steps),
      skipped.flier_velocity.x(), skipped.flier_velocity.z());
  EXPECT_EQ(full.skipped, 0);
  EXPECT_GT(full.contact_steps, 0);
  EXPECT_LT(full.flier_velocity.z(), -0.1);  // struck down
  EXPECT_GT(skipped.skipped, 10000);         // the approach skipped
  EXPECT_EQ(skipped.contact_steps, full.contact_steps);
  EXPECT_LT((skipped.flier_velocity - full.flier_velocity).norm(), 1e-9);
}

}  // namespace
}  // namespace regolith
