// A meshed cube dropped onto a settled bed comes to rest (tests/physics/data/cube_on_bed.toml):
// at the end it neither moves nor turns, and the grains carry its weight. The scenario goes
// through the same path as `regolith run`: TOML, bed fill and settle, mass properties of the
// cube from its closed mesh and density, Bullet body, grain-mesh contacts.
#include <gtest/gtest.h>

#include <cstdio>

#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

TEST(BodiesOnBed, MeshedCubeDroppedOnBedComesToRest) {
  Scenario s = load_scenario(
      std::filesystem::path(REGOLITH_SOURCE_DIR) / "tests/physics/data/cube_on_bed.toml", {});
  regolith::Setup setup = build_setup(s, 1, {});  // one thread: ctest runs tests side by side
  Simulation& sim = *setup.sim;
  ASSERT_NE(sim.bodies(), nullptr);
  const RigidBodies& rb = *sim.bodies();
  const double m = rb.spec(0).mass;
  EXPECT_NEAR(m, 1100.0 * 8e-6, 1e-12);  // density x (2 cm)^3 from the mesh
  const std::int64_t steps = std::llround(s.duration / sim.settings().dt);
  double max_speed = 0, last_contact_z = 0;
  Vec3 mean_force = Vec3::Zero();
  int tail = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.step();
    max_speed = std::max(max_speed, rb.velocity(0).norm());
    if (k >= steps - steps / 10) {  // average the contact force over the last 10% of the run
      mean_force += sim.diagnostics().body_force[0];
      ++tail;
    }
  }
  mean_force /= tail;
  last_contact_z = rb.com(0).z();
  const double weight = m * 9.81;
  std::printf(
      "cube on bed: %lld steps of %g s; max speed %.3f m/s, final speed %.2e m/s, spin "
      "%.2e rad/s, centre at z = %.4f m; contact force over the last 10%%: (%.3e, %.3e, "
      "%.3e) N vs weight %.3e N\n",
      (long long)steps, sim.settings().dt, max_speed, rb.velocity(0).norm(), rb.spin(0).norm(),
      last_contact_z, mean_force.x(), mean_force.y(), mean_force.z(), weight);
  EXPECT_GT(max_speed, 0.3);               // it did fall (dropped at 0.3 m/s)
  EXPECT_LT(rb.velocity(0).norm(), 2e-3);  // m/s: at rest, against ~1 m/s of a free fall
  EXPECT_LT(rb.spin(0).norm(), 0.2);       // rad/s
  EXPECT_NEAR(mean_force.z(), weight, 0.05 * weight);  // the grains carry the weight
  EXPECT_LT(std::hypot(mean_force.x(), mean_force.y()), 0.05 * weight);
}

}  // namespace
}  // namespace regolith
