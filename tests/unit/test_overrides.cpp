// `--set KEY=VALUE` in its success path (load_scenario's overrides, docs/scenarios.md
// "Overrides"): the overridden values reach the resolved scenario, the last of two settings of a
// key wins, an entry of an array of tables is selected by its index, and a run of the resolved
// scenario obeys the overridden physics: a grain launched at the overridden velocity rebounds
// from the floor with the overridden restitution, at the k_n derived from the overridden v_max.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cstdio>

#include "../support/scenario_file.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

// Two resting grains over a floor in 1 g, with a given k_n and dt; the overrides below make it
// a zero-gravity drop of the first grain at 0.5 m/s.
const char* kBase = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
[materials.glass]
preset = "glass_beads"
[contact]
k_n = 1e4
[timestep]
dt = 2e-6
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
[[grains.list]]
position = [0.0, 0.0, 0.002]
radius = 1e-3
material = "glass"
[[grains.list]]
position = [0.01, 0.0, 0.0045]
radius = 1e-3
material = "glass"
)";

const std::vector<std::string> kOverrides = {
    "simulation.gravity=[0, 0, 0]",
    "grains.list.0.velocity=[0.0, 0.0, -0.5]",
    "materials.glass.restitution_normal=0.3",  // over the preset's 0.95 ...
    "materials.glass.restitution_normal=0.7",  // ... and the last one given wins
    "contact.k_n=auto",
    "timestep.dt=auto",
    "timestep.v_max=0.5",
};

TEST(Overrides, SetValuesReachTheResolvedScenario) {
  const Scenario s = load_scenario(testing::ScenarioFile("set_values", kBase), kOverrides);
  std::printf(
      "after --set: gravity (%g, %g, %g), grain 0 velocity (%g, %g, %g) m/s, grain 1 velocity "
      "(%g, %g, %g), glass eps_n %g (preset 0.95), eps_t %g (preset), k_n %g, dt %g, v_max %g\n",
      s.gravity.x(), s.gravity.y(), s.gravity.z(), s.grains[0].velocity.x(),
      s.grains[0].velocity.y(), s.grains[0].velocity.z(), s.grains[1].velocity.x(),
      s.grains[1].velocity.y(), s.grains[1].velocity.z(), s.materials[0].restitution_normal,
      s.materials[0].restitution_tangential, s.contact.k_n, s.timestep.dt, s.timestep.v_max);
  EXPECT_EQ(s.gravity, Vec3::Zero());
  EXPECT_EQ(s.grains[0].velocity, Vec3(0, 0, -0.5));
  EXPECT_EQ(s.grains[1].velocity, Vec3::Zero());  // only the indexed entry
  EXPECT_EQ(s.grains[1].position, Vec3(0.01, 0, 0.0045));
  EXPECT_EQ(s.materials[0].restitution_normal, 0.7);
  EXPECT_EQ(s.materials[0].restitution_tangential, 1.0);  // the rest of the preset stays
  EXPECT_EQ(s.materials[0].friction_static, 0.41);
  EXPECT_EQ(s.contact.k_n, 0.0);  // "auto"
  EXPECT_EQ(s.timestep.dt, 0.0);
  EXPECT_EQ(s.timestep.v_max, 0.5);
  // the resolved text (stored in the run file and checkpoints) is the overridden document
  const toml::table resolved = toml::parse(s.resolved_toml);
  EXPECT_EQ(resolved.at_path("materials.glass.restitution_normal").value<double>(), 0.7);
  EXPECT_EQ(resolved.at_path("timestep.v_max").value<double>(), 0.5);
  EXPECT_EQ(resolved.at_path("contact.k_n").value<std::string>(), "auto");
}

TEST(Overrides, RunOfTheOverriddenScenarioReboundsWithTheOverriddenRestitution) {
  Scenario s = load_scenario(testing::ScenarioFile("set_run", kBase), kOverrides);
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  // k_n from Eq. 1.13 with v_max = 0.5 m/s: m = 2500 x 4/3 pi (1e-3)^3 = 1.0471975512e-5 kg,
  // x_max = 1e-5 m, k_n = 1.0471975512e-5 x (0.5 / 1e-5)^2 = 26179.938780 N/m; dt = t_c / 30
  // with t_c = pi sqrt(5.235987756e-6 / 26179.938780) = pi sqrt(2e-10) = 4.4428829e-5 s
  EXPECT_NEAR(setup.timestep.k_n, 26179.938780, 1e-6);
  EXPECT_NEAR(sim.settings().dt, 4.4428829e-5 / 30, 1e-13);
  ASSERT_EQ(sim.grains.velocity[0], Vec3(0, 0, -0.5));
  int contact_steps = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    if (sim.diagnostics().wall_contacts > 0)
      ++contact_steps;
    else if (contact_steps > 0)
      break;
  }
  const double eps = sim.grains.velocity[0].z() / 0.5;
  std::printf(
      "overridden scenario: k_n %.6f N/m, dt %.6e s; grain 0 rebounds at %.6f m/s, eps %.5f vs "
      "the overridden 0.7 (%+.3f%%); grain 1 moves at %.2e m/s\n",
      setup.timestep.k_n, sim.settings().dt, sim.grains.velocity[0].z(), eps, 100 * (eps / 0.7 - 1),
      sim.grains.velocity[1].norm());
  ASSERT_GT(contact_steps, 0);
  // at 30 steps per contact eps is within 0.6% (docs/design.md, test_restitution.cpp)
  EXPECT_NEAR(eps, 0.7, 0.01 * 0.7);
  EXPECT_EQ(sim.grains.velocity[1], Vec3::Zero());  // no gravity: it stays at rest
}

}  // namespace
}  // namespace regolith
