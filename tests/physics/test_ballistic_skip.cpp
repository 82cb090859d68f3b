// The ballistic skip (simulation.ballistic_skip, Simulation::ballistic_clear): while the grains
// are at rest and every body is clear of them, a step moves the bodies alone. A shell body
// flies at grains at rest (no gravity, so they stay exactly at rest) and strikes one: with the
// skip on, the steps before it comes near are skipped, and its whole trajectory, through the
// impact, is that of the run without the skip, bit for bit; the struck grain's too.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/harness.hpp"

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
  Wall w;
  w.name = "ball";
  w.body = 0;
  w.shape = WallShape::kSphereShell;
  w.side = WallSide::kOuter;
  w.shell_radius = 0.02;
  w.origin0 = b.com;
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

}  // namespace
}  // namespace regolith
