// Fixed grains (Particles::fix: glued, at rest, infinite mass and inertia): a grain striking a
// fixed grain head-on moves exactly as one striking a floor plane at the fixed grain's top (an
// immovable obstacle: reduced mass m, the same spring-dashpot), so it rebounds at eps_n; the
// fixed grain never moves; fixed grains neither meet each other nor the walls.
#include <gtest/gtest.h>

#include "../support/harness.hpp"

namespace regolith {
namespace {

using testing::contact;
using testing::expected_duration;
using testing::material;
using testing::settings;

// A 1 mm grain dropped at 0.5 m/s (no gravity) onto an obstacle whose top is at z = 0: a fixed
// grain of radius `r_fixed` centred at z = -r_fixed, or (r_fixed = 0) a floor plane at z = 0.
// 40 steps over the contact, the contact beginning 0.37 of a step after a whole step.
std::unique_ptr<Simulation> drop(double r_fixed, double eps) {
  const double r = 1e-3, v = 0.5, k = 1e4;
  const double m = 2500 * 4.0 / 3.0 * kPi * r * r * r;
  const double dt = expected_duration(k, m, eps) / 40;
  Particles p;
  p.add(0, Vec3(0, 0, r + 3.37 * v * dt), Vec3(0, 0, -v), Vec3::Zero(), r, 2500, 0);
  std::vector<Wall> walls;
  if (r_fixed > 0) {
    p.add(1, Vec3(0, 0, -r_fixed), Vec3::Zero(), Vec3::Zero(), r_fixed, 2500, 0);
    p.fix(1);
  } else {
    walls.push_back(testing::floor_plane());
  }
  auto sim =
      std::make_unique<Simulation>(p, walls, std::vector<Material>{material(eps, 1.0, 0.3)},
                                   contact(k), std::vector<MaterialPairOverride>{}, settings(dt));
  sim->initialize();
  return sim;
}

TEST(FixedGrains, AGrainStrikingAFixedGrainRecoilsAsFromAWall) {
  for (double eps : {0.2, 0.55, 0.9}) {
    for (double r_fixed : {1e-3, 5e-3}) {
      auto on_grain = drop(r_fixed, eps);
      auto on_wall = drop(0, eps);
      const Vec3 fixed_at = on_grain->grains.position[1];
      int touching = 0;
      for (int s = 0; s < 200; ++s) {
        on_grain->step();
        on_wall->step();
        touching += on_grain->diagnostics().contacts > 0;
        // the same 1-D motion: overlaps r + r_f - |d| and r - z agree to round-off
        ASSERT_NEAR(on_grain->grains.position[0].z(), on_wall->grains.position[0].z(), 1e-15)
            << "eps " << eps << " step " << s;
        ASSERT_NEAR(on_grain->grains.velocity[0].z(), on_wall->grains.velocity[0].z(), 1e-12);
        ASSERT_EQ(on_grain->grains.position[1], fixed_at) << "a fixed grain moved";
        ASSERT_EQ(on_grain->grains.velocity[1], Vec3::Zero());
      }
      EXPECT_GT(touching, 30) << "40 steps over the contact";
      // and the rebound is eps_n's: 0.5 m/s in, eps 0.5 m/s out (to the 1% the onset leaves at
      // 40 steps a contact, tests/physics/test_restitution.cpp)
      EXPECT_NEAR(on_grain->grains.velocity[0].z() / 0.5, eps, 0.01 * eps) << "eps " << eps;
    }
  }
}

TEST(FixedGrains, FixedGrainsMeetNeitherEachOtherNorTheWalls) {
  Particles p;
  // two fixed grains overlapping by half a radius, both half sunk in the floor, and a free grain
  // at rest on top of them
  p.add(0, Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 0);
  p.add(1, Vec3(1.5e-3, 0, 0), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 0);
  p.add(2, Vec3(0.75e-3, 0, 1.9e-3), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 0);
  p.fix(0);
  p.fix(1);
  Simulation sim(p, {testing::floor_plane()}, {material(0.5, 0.5, 0.5)}, contact(1e4), {},
                 settings(1e-6, Vec3(0, 0, -9.81)));
  sim.initialize();
  EXPECT_EQ(sim.neighbours().pair_count(), 2u) << "the free grain's two pairs, not the fixed pair";
  for (int s = 0; s < 20000; ++s) sim.step();  // 20 ms
  EXPECT_EQ(sim.diagnostics().wall_contacts, 0);
  EXPECT_EQ(sim.diagnostics().contacts, 2);
  EXPECT_EQ(sim.grains.position[0], Vec3(0, 0, 0));
  EXPECT_EQ(sim.grains.position[1], Vec3(1.5e-3, 0, 0));
  // the free grain settles in the saddle between them and stays: its weight carried by the
  // two contacts, so the sum of its forces vanishes (no fixed grain pushes back through a wall)
  EXPECT_LT(sim.grains.velocity[2].norm(), 1e-4);
  EXPECT_NEAR(sim.grains.position[2].x(), 0.75e-3, 1e-9) << "symmetric";
  EXPECT_EQ(sim.diagnostics().wall_force[0], Vec3::Zero());
  EXPECT_TRUE(std::isfinite(sim.kinetic_energy()));
}

}  // namespace
}  // namespace regolith
