// Contact parameters of a pair of materials (resolve_pair_table, docs/scenarios.md): each
// coefficient of two different materials is the arithmetic mean of the two materials' values,
// unless a [[contact.pair]] entry gives it; k_t = k_t_over_k_n k_n, k_r = k_r_over_k_t k_t,
// k_tw = k_tw_over_k_t k_t; each dashpot per sqrt(reduced mass) is
// -2 ln(eps) sqrt(k / (pi^2 + ln^2 eps)) (Schwartz et al. 2012, Eq. 6-7). Checked on the
// PairParams resolved from a two-material scenario, and in its physical consequence: a grain of
// one material rebounds from a wall of the other with the mixed (or the overriding) eps.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/harness.hpp"
#include "../support/scenario_file.hpp"
#include "io/scenario_reader.hpp"

namespace regolith {
namespace {

const char* kTwoMaterials = R"(
[simulation]
duration = 0.01
[materials.alpha]
density = 2000.0
restitution_normal = 0.9
restitution_tangential = 0.8
friction_static = 0.2
friction_rolling = 0.1
friction_twisting = 0.05
restitution_rolling = 0.6
restitution_twisting = 0.4
[materials.beta]
density = 3000.0
restitution_normal = 0.3
restitution_tangential = 0.4
friction_static = 0.6
friction_rolling = 0.3
friction_twisting = 0.15
restitution_rolling = 1.0
restitution_twisting = 0.8
[contact]
k_n = 1e4
k_t_over_k_n = 0.25
k_r_over_k_t = 2.0
k_tw_over_k_t = 0.5
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "beta"
[[grains.list]]
position = [0.0, 0.0, 0.002]
radius = 1e-3
material = "alpha"
)";

// The dashpot per sqrt(mass) of a spring k and restitution eps, written out here (Schwartz et al.
// 2012, Eq. 6-7): the damped oscillator of that C loses the factor eps of its speed in half a
// period.
double dashpot(double k, double eps) {
  const double l = std::log(eps);
  return -2 * l * std::sqrt(k / (kPi * kPi + l * l));
}

struct Coefficients {
  double eps_n, eps_t, mu_s, mu_r, mu_t, eps_r, eps_tw;
};

void expect_pair(const PairParams& p, const Coefficients& c, const char* what) {
  std::printf(
      "%s: k_n %g, k_t %g, k_r %g, k_tw %g N/m; damp_n %.6f (eps %.3f), damp_t %.6f (eps %.3f), "
      "damp_r %.6f (eps %.3f), damp_tw %.6f (eps %.3f); mu_s %.3f, mu_r %.3f, mu_t %.3f\n",
      what, p.k_n, p.k_t, p.k_r, p.k_tw, p.damp_n, c.eps_n, p.damp_t, c.eps_t, p.damp_r, c.eps_r,
      p.damp_tw, c.eps_tw, p.mu_s, p.mu_r, p.mu_t);
  EXPECT_DOUBLE_EQ(p.k_n, 1e4) << what;
  EXPECT_DOUBLE_EQ(p.k_t, 2500.0) << what;   // 0.25 x 1e4
  EXPECT_DOUBLE_EQ(p.k_r, 5000.0) << what;   // 2 x 2500
  EXPECT_DOUBLE_EQ(p.k_tw, 1250.0) << what;  // 0.5 x 2500
  EXPECT_NEAR(p.damp_n, dashpot(1e4, c.eps_n), 1e-12 * p.damp_n) << what;
  EXPECT_NEAR(p.damp_t, dashpot(2500, c.eps_t), 1e-12 * p.damp_t) << what;
  EXPECT_NEAR(p.damp_r, dashpot(5000, c.eps_r), 1e-12 + 1e-12 * p.damp_r) << what;
  EXPECT_NEAR(p.damp_tw, dashpot(1250, c.eps_tw), 1e-12 * p.damp_tw) << what;
  EXPECT_NEAR(p.mu_s, c.mu_s, 1e-15) << what;
  EXPECT_NEAR(p.mu_r, c.mu_r, 1e-15) << what;
  EXPECT_NEAR(p.mu_t, c.mu_t, 1e-15) << what;
}

const Coefficients kAlpha{0.9, 0.8, 0.2, 0.1, 0.05, 0.6, 0.4};
const Coefficients kBeta{0.3, 0.4, 0.6, 0.3, 0.15, 1.0, 0.8};
// the arithmetic means: (0.9 + 0.3) / 2, (0.8 + 0.4) / 2, ...
const Coefficients kMixed{0.6, 0.6, 0.4, 0.2, 0.1, 0.8, 0.6};

TEST(MaterialPairs, UnlikeMaterialsTakeTheArithmeticMeans) {
  const Scenario s = load_scenario(testing::ScenarioFile("pairs_mean", kTwoMaterials), {});
  ASSERT_EQ(s.materials.size(), 2u);
  const std::size_t a = s.material_index.at("alpha"), b = s.material_index.at("beta");
  const std::vector<PairParams> t = resolve_pair_table(s.materials, s.contact, s.pair_overrides);
  ASSERT_EQ(t.size(), 4u);
  expect_pair(t[a * 2 + a], kAlpha, "alpha-alpha");
  expect_pair(t[b * 2 + b], kBeta, "beta-beta");
  expect_pair(t[a * 2 + b], kMixed, "alpha-beta");
  expect_pair(t[b * 2 + a], kMixed, "beta-alpha");
}

TEST(MaterialPairs, ContactPairOverridesTheGivenCoefficientsOnly) {
  // the pair named in either order; the keys it does not give stay the means
  const std::string text = std::string(kTwoMaterials) + R"(
[[contact.pair]]
materials = ["beta", "alpha"]
restitution_normal = 0.25
friction_static = 1.0
)";
  const Scenario s = load_scenario(testing::ScenarioFile("pairs_override", text), {});
  ASSERT_EQ(s.pair_overrides.size(), 1u);
  const std::size_t a = s.material_index.at("alpha"), b = s.material_index.at("beta");
  const std::vector<PairParams> t = resolve_pair_table(s.materials, s.contact, s.pair_overrides);
  Coefficients over = kMixed;
  over.eps_n = 0.25;
  over.mu_s = 1.0;
  expect_pair(t[a * 2 + b], over, "alpha-beta, overridden");
  expect_pair(t[b * 2 + a], over, "beta-alpha, overridden");
  expect_pair(t[a * 2 + a], kAlpha, "alpha-alpha");  // untouched
  expect_pair(t[b * 2 + b], kBeta, "beta-beta");
}

// A grain of alpha falls onto the plane of beta (no gravity, no friction in the way: head on)
// at 300 steps per contact: the separation speed over the approach speed.
double rebound(const Scenario& s) {
  const double k = s.contact.k_n, r = 1e-3, v = 0.5;
  const Material& alpha = s.materials[s.material_index.at("alpha")];
  const double m = alpha.density * 4.0 / 3.0 * kPi * r * r * r;
  const double dt = kPi * std::sqrt(m / k) / 300;
  Particles p;
  p.add(0, Vec3(0, 0, r + 3.3 * v * dt), Vec3(0, 0, -v), Vec3::Zero(), r, alpha.density,
        s.material_index.at("alpha"));
  Simulation sim(p, s.walls, s.materials, s.contact, s.pair_overrides, testing::settings(dt));
  sim.initialize();
  int contact_steps = 0;
  for (int step = 0; step < 5000; ++step) {
    sim.step();
    if (sim.diagnostics().wall_contacts > 0)
      ++contact_steps;
    else if (contact_steps > 0)
      break;
  }
  return sim.grains.velocity[0].z() / v;
}

TEST(MaterialPairs, GrainReboundsFromAWallOfAnotherMaterialWithTheMixedRestitution) {
  const Scenario mean = load_scenario(testing::ScenarioFile("pairs_bounce", kTwoMaterials), {});
  ASSERT_EQ(mean.walls[0].material, mean.material_index.at("beta"));
  const double e_mean = rebound(mean);
  // the same with the pair overridden through --set (the whole array of tables replaced)
  const Scenario over =
      load_scenario(testing::ScenarioFile("pairs_bounce_set", kTwoMaterials),
                    {"contact.pair=[{materials=[\"alpha\", \"beta\"], restitution_normal=0.25}]"});
  const double e_over = rebound(over);
  std::printf(
      "alpha grain (eps 0.9) on a beta wall (eps 0.3): rebound %.5f vs the mean 0.6 (%+.3f%%); "
      "with [[contact.pair]] eps = 0.25: %.5f (%+.3f%%)\n",
      e_mean, 100 * (e_mean / 0.6 - 1), e_over, 100 * (e_over / 0.25 - 1));
  EXPECT_NEAR(e_mean, 0.6, 0.005 * 0.6);
  EXPECT_NEAR(e_over, 0.25, 0.005 * 0.25);
}

}  // namespace
}  // namespace regolith
