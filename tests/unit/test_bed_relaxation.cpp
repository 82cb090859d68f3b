// A bed settled on a softer spring starts the run at rest on the run's own spring (build_setup
// relaxes it, docs/scenarios.md "Settling the bed"): at t = 0 the walls carry the bed's weight,
// sum of m g, to a few percent, and the first milliseconds of the run put almost no kinetic
// energy into it. Without the relaxation the floor pushed with 1 / stiffness_factor times the
// weight and the bed sprang up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "../support/scenario_file.hpp"
#include "../support/small_glass_bed.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

const char* kBed = testing::kSmallGlassBed;

TEST(BedRelaxation, BedSettledOnASofterSpringStartsTheRunAtRestUnderItsWeight) {
  Scenario s = load_scenario(testing::ScenarioFile("bed_relaxation", kBed), {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  const double g = 9.81;
  double weight = 0;
  for (double m : sim.grains.mass) weight += m * g;
  const double d = 2e-3;  // m, grain diameter
  // the force of the grains on the walls at t = 0, upward positive (as the weight)
  const double floor0 = -sim.diagnostics().wall_force[0].z();
  const double walls0 = floor0 - sim.diagnostics().wall_force[1].z();
  double ke_max = sim.kinetic_energy();
  const double t_end = 2e-3;  // s, ~ 40 contact durations
  double late = 0;            // the walls' mean force over the second millisecond
  long late_steps = 0;
  while (sim.time() < t_end) {
    sim.step();
    ke_max = std::max(ke_max, sim.kinetic_energy());
    if (sim.time() > 1e-3) {
      late -= sim.diagnostics().wall_force[0].z() + sim.diagnostics().wall_force[1].z();
      ++late_steps;
    }
  }
  late /= late_steps;
  std::printf(
      "weight %g N; at t = 0: floor %g N, floor + side %g N (%.2f%% off); from 1 to 2 ms: %g N "
      "(%.2f%% off); relaxation %lld steps (%g s); max KE in the first %g s %g J = %g of N m g d\n",
      weight, floor0, walls0, 100 * (walls0 / weight - 1), late, 100 * (late / weight - 1),
      (long long)setup.relaxation.steps, setup.relaxation.time, t_end, ke_max,
      ke_max / (weight * d));
  EXPECT_GT(setup.relaxation.steps, 0);
  // No overlaps left from the soft spring push the bed up at t = 0 (before the relaxation,
  // 1 / 0.04 = 25 times the weight); grains still settling onto the bed within the energy target
  // may leave the walls short of it then (the relaxation allows it: docs/scenarios.md), but the
  // bed rests on them within the first millisecond, without moving (the energy bound).
  EXPECT_LT(walls0, 1.03 * weight);
  EXPECT_NEAR(late, weight, 0.03 * weight);
  EXPECT_LT(floor0, 1.03 * weight);  // the side carries its share by friction, not more
  EXPECT_GT(floor0, 0.5 * weight);
  EXPECT_LT(ke_max, 1e-3 * weight * d);
}

// The same bed settled at 1 g for a run at 0.01 g: relaxed under the run's gravity, the walls
// carry its weight at 0.01 g, and the overlaps that carried its 1 g weight (100 times more) do
// not unload into motion at t = 0. Relaxed under the settling gravity, the floor pushed with
// 100 times the run's weight and the first 2 ms gave the bed ~100 times the energy bound below.
// The unloading on the soft spring (gravity ramped from 1 g to 0.01 g x 0.04) brings it to the
// run's overlaps before the spring changes: a linear contact's forces at fixed overlaps scale
// with k_n, so the walls push no more than the run's weight when the relaxation starts (without
// the unloading they pushed with 100 / 25 = 4 times it).
TEST(BedRelaxation, BedSettledAtOneGStartsALowGravityRunAtRestUnderItsRunWeight) {
  std::string text = kBed;
  const std::string g1 = "gravity = [0.0, 0.0, -9.81]";
  text.replace(text.find(g1), g1.size(), "gravity = [0.0, 0.0, -0.0981]");
  const std::string settle = "settle = { ";
  text.replace(text.find(settle), settle.size(), "settle = { gravity = [0.0, 0.0, -9.81], ");
  Scenario s = load_scenario(testing::ScenarioFile("bed_relaxation_low_g", text), {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  double weight = 0;  // at the run's gravity
  for (double m : sim.grains.mass) weight += m * 0.0981;
  const double d = 2e-3;
  const double walls0 = -sim.diagnostics().wall_force[0].z() - sim.diagnostics().wall_force[1].z();
  double ke_max = sim.kinetic_energy();
  // the walls' mean force over 10-20 ms: at 0.01 g a grain closes a gap h in sqrt(2 h / g), 10
  // times more slowly than at 1 g (there 1-2 ms)
  double late = 0;
  long late_steps = 0;
  while (sim.time() < 2e-2) {
    sim.step();
    ke_max = std::max(ke_max, sim.kinetic_energy());
    if (sim.time() > 1e-2) {
      late -= sim.diagnostics().wall_force[0].z() + sim.diagnostics().wall_force[1].z();
      ++late_steps;
    }
  }
  late /= late_steps;
  std::printf(
      "run weight %g N; walls at t = 0 %g N (%.2f%% off); relaxation %lld steps; max KE "
      "%g J = %g of N m g d\n",
      weight, walls0, 100 * (walls0 / weight - 1), (long long)setup.relaxation.steps, ke_max,
      ke_max / (weight * d));
  std::printf("walls at the relaxation's start %g N (%.2f%% off); unloading %g s\n",
              setup.relaxation.wall_force_start,
              100 * (setup.relaxation.wall_force_start / weight - 1), setup.unload_time);
  std::printf("walls from 10 to 20 ms %g N (%.2f%% off)\n", late, 100 * (late / weight - 1));
  EXPECT_GT(setup.unload_time, 0.0);
  EXPECT_LT(setup.relaxation.wall_force_start, 1.05 * weight);  // (4 times it, not unloaded)
  EXPECT_TRUE(setup.relaxation.at_rest);
  // No more than the weight: no overlaps left over from 1 g push the bed up. The relaxation's
  // end allows a deficit (grains still settling onto the bed within its kinetic-energy target,
  // docs/scenarios.md); the bed rests on the walls within the first 10 ms.
  EXPECT_LT(walls0, 1.03 * weight);
  EXPECT_NEAR(late, weight, 0.03 * weight);
  EXPECT_LT(ke_max, 1e-3 * weight * d);
}

}  // namespace
}  // namespace regolith
