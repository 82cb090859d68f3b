// The derived normal stiffness and time step (src/sim/timestep.cpp, docs/scenarios.md "How k_n
// and dt are derived") against values worked out by hand for concrete scenarios:
//   Eq. 1.13 (kinetic)     k_n = m (v_max / x_max)^2,          x_max = overlap_max r_min
//   Eq. 1.14 (overburden)  k_n = phi rho g H s^2 / x_max
//   Eq. 2.1, Sec. 2.3.3    dt = t_c / steps_per_contact,        t_c = pi sqrt((m_min / 2) / k_n)
// (thesis Sec. 1.3 and 2.3.3). The arithmetic is in the comments; the numbers are typed in.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/scenario_file.hpp"
#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"
#include "sim/timestep.hpp"

namespace regolith {
namespace {

// Two glass grains (2500 kg/m^3) of radii 1 mm and 2 mm, and a 1 cm steel impactor, which lies
// above 4 median radii (median 2 mm: 1 cm > 8 mm) and so is no bed grain. Gravity 9.81 m/s^2,
// H = 0.1 m given, phi = 0.6 and overlap_max = 0.01 (the defaults), v_max = 1 m/s.
const char* kListed = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
[materials.glass]
density = 2500.0
[materials.steel]
density = 7600.0
[contact]
k_n = "auto"
[timestep]
dt = "auto"
v_max = 1.0
bed_height = 0.1
[[grains.list]]
position = [0.0, 0.0, 0.001]
radius = 1e-3
material = "glass"
[[grains.list]]
position = [0.01, 0.0, 0.002]
radius = 2e-3
material = "glass"
[[grains.list]]
position = [0.0, 0.0, 0.05]
radius = 1e-2
material = "steel"
)";

DerivedTimestep derived(const std::string& name, const std::string& text,
                        const std::vector<std::string>& overrides = {}) {
  const Scenario s = load_scenario(testing::ScenarioFile(name, text), overrides);
  return derive_timestep(timestep_inputs(s), grain_masses(s));
}

void report(const char* what, const DerivedTimestep& d) {
  std::printf(
      "%s: m = %.10e kg, r_min = %g m, k_n (Eq. 1.13) = %.10e N/m, k_n (Eq. 1.14) = %.10e N/m, "
      "k_n = %.10e N/m, t_c = %.10e s, dt = %.10e s, %.6f steps per contact, skin %g m\n",
      what, d.typical_mass, d.smallest_radius, d.k_n_kinetic, d.k_n_overburden, d.k_n,
      d.shortest_contact, d.dt, d.steps_per_contact, d.skin);
}

#define EXPECT_REL(a, b, tol) EXPECT_NEAR(a, b, (tol)*std::abs(b))

TEST(DerivedTimestep, KineticRegimeEq113) {
  const DerivedTimestep d = derived("timestep_kinetic", kListed);
  report("kinetic regime", d);
  // masses: 4/3 pi rho = 10471.975512 kg/m^3;  m1 = 10471.975512 x 1e-9 = 1.0471975512e-5 kg,
  // m2 = 10471.975512 x 8e-9 = 8.3775804096e-5 kg;  typical (mean) m = 4.7123889804e-5 kg
  EXPECT_REL(d.typical_mass, 4.7123889804e-5, 1e-10);
  EXPECT_EQ(d.smallest_radius, 1e-3);
  EXPECT_EQ(d.median_radius, 2e-3);
  // x_max = 0.01 x 1e-3 = 1e-5 m;  Eq. 1.13: 4.7123889804e-5 x (1 / 1e-5)^2 = 471238.89804 N/m
  EXPECT_REL(d.k_n_kinetic, 471238.89804, 1e-10);
  // Eq. 1.14: rho = 2500 (both grains glass); s = 2 ((1e-9 + 8e-9) / 2)^(1/3) = 2 x 1.6509636e-3
  // = 3.3019272e-3 m, s^2 = 1.0902724e-5 m^2; phi rho g H = 0.6 x 2500 x 9.81 x 0.1 = 1471.5 Pa;
  // 1471.5 x 1.0902724e-5 / 1e-5 = 1604.3358 N/m
  EXPECT_REL(d.k_n_overburden, 1604.3358, 1e-7);
  EXPECT_FALSE(d.k_n_given);
  EXPECT_EQ(d.k_n, d.k_n_kinetic);  // the larger
  // t_c = pi sqrt((1.0471975512e-5 / 2) / 471238.89804) = pi sqrt(1.1111111e-11)
  //     = pi x 3.3333333e-6 = 1.0471975512e-5 s;  dt = t_c / 30 = 3.4906585040e-7 s
  EXPECT_REL(d.shortest_contact, 1.0471975512e-5, 1e-9);
  EXPECT_REL(d.dt, 3.4906585040e-7, 1e-9);
  EXPECT_FALSE(d.dt_given);
  EXPECT_NEAR(d.steps_per_contact, 30.0, 1e-9);
  // at v_max the largest overlap is v_max sqrt(m / k_n) = sqrt(1e-10) = 1e-5 m = x_max
  EXPECT_REL(d.expected_overlap_kinetic, 1e-5, 1e-9);
  // skin: 0.2 x the median radius = 4e-4 m
  EXPECT_REL(d.skin, 4e-4, 1e-12);
}

TEST(DerivedTimestep, OverburdenRegimeEq114) {
  // v_max = 0.01 m/s: Eq. 1.13 gives 4.7123889804e-5 x (0.01 / 1e-5)^2 = 47.123889804 N/m, below
  // Eq. 1.14's 1604.3358 N/m, which is taken
  const DerivedTimestep d = derived("timestep_overburden", kListed, {"timestep.v_max=0.01"});
  report("overburden regime", d);
  EXPECT_REL(d.k_n_kinetic, 47.123889804, 1e-10);
  EXPECT_REL(d.k_n_overburden, 1604.3358, 1e-7);
  EXPECT_EQ(d.k_n, d.k_n_overburden);
  // t_c = pi sqrt(5.235987756e-6 / 1604.3358) = pi sqrt(3.2636483e-9) = pi x 5.7128350e-5
  //     = 1.7947400e-4 s;  dt = 5.9824668e-6 s
  EXPECT_REL(d.shortest_contact, 1.7947400e-4, 1e-7);
  EXPECT_REL(d.dt, 5.9824668e-6, 1e-7);
  // the static overlap at the bed's bottom is then x_max itself, 1e-5 m
  EXPECT_REL(d.expected_overlap_overburden, 1e-5, 1e-9);
}

TEST(DerivedTimestep, GivenStepAndStepsPerContact) {
  // dt = 1e-7 s given: 1.0471975512e-5 / 1e-7 = 104.71975512 steps per contact
  DerivedTimestep d = derived("timestep_given", kListed, {"timestep.dt=1e-7"});
  report("dt given", d);
  EXPECT_TRUE(d.dt_given);
  EXPECT_EQ(d.dt, 1e-7);
  EXPECT_REL(d.steps_per_contact, 104.71975512, 1e-9);
  // steps_per_contact = 50: dt = 1.0471975512e-5 / 50 = 2.0943951024e-7 s
  d = derived("timestep_50", kListed, {"timestep.steps_per_contact=50"});
  EXPECT_REL(d.dt, 2.0943951024e-7, 1e-9);
  // k_n given 1e4 N/m: t_c = pi sqrt(5.235987756e-6 / 1e4) = pi x 2.2882281e-5 = 7.1886805e-5 s
  d = derived("timestep_kn", kListed, {"contact.k_n=1e4"});
  EXPECT_TRUE(d.k_n_given);
  EXPECT_EQ(d.k_n, 1e4);
  EXPECT_REL(d.shortest_contact, 7.1886805e-5, 1e-7);
  // a given dt of 1e-5 s resolves it with 7.19 steps only, below min_steps_per_contact = 10
  try {
    derived("timestep_coarse", kListed, {"contact.k_n=1e4", "timestep.dt=1e-5"});
    ADD_FAILURE() << "a dt of 7 steps per contact was accepted";
  } catch (const InputError& e) {
    std::printf("refused: %s\n", e.what());
    EXPECT_EQ(e.key(), "timestep.dt");
    EXPECT_NE(std::string(e.what()).find("only 7.18868 steps"), std::string::npos);
  }
}

TEST(DerivedTimestep, BedHeightEstimatedFromTheBed) {
  // 100 mono grains of 1 mm in a 1 cm x 1 cm box: V = 100 x 4/3 pi 1e-9 = 4.1887902e-7 m^3,
  // H = V / (phi A) = 4.1887902e-7 / (0.6 x 1e-4) = 6.9813170e-3 m; s = 2 mm, x_max = 1e-5 m:
  // Eq. 1.14 = 0.6 x 2500 x 9.81 x 6.9813170e-3 x 4e-6 / 1e-5 = 41.092032 N/m (phi cancels).
  // m = 1.0471975512e-5 kg; t_c = pi sqrt(5.235987756e-6 / 41.092032) = pi x 3.5696078e-4
  // = 1.1214254e-3 s; dt = 3.7380846e-5 s
  const char* bed = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
[materials.glass]
density = 2500.0
[grains.bed]
count = 100
material = "glass"
size = { type = "mono", radius = 1e-3 }
region = { type = "box", lo = [0.0, 0.0, 0.0], hi = [0.01, 0.01, 0.05] }
)";
  const DerivedTimestep d = derived("timestep_bed", bed);
  report("bed, H estimated", d);
  EXPECT_REL(d.bed_height, 6.9813170e-3, 1e-7);
  EXPECT_EQ(d.k_n_kinetic, 0);  // no v_max
  EXPECT_REL(d.k_n, 41.092032, 1e-7);
  EXPECT_REL(d.shortest_contact, 1.1214254e-3, 1e-7);
  EXPECT_REL(d.dt, 3.7380846e-5, 1e-7);
}

// The derivation needs no scenario: its inputs and the grains. The two glass grains of kListed
// (the steel impactor is no bed grain, and the median radius is 2 mm with or without it) give
// the numbers of KineticRegimeEq113; a bed area instead of a height gives H = V / (phi A) =
// 4/3 pi 9e-9 / (0.6 x 1e-4) = 2 pi 1e-4 m; too coarse a step is refused naming the inputs' file.
TEST(DerivedTimestep, FromItsInputsAlone) {
  Particles grains;
  grains.add(0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500.0, 0);
  grains.add(1, Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 2500.0, 0);
  TimestepInputs in;
  in.file = "inputs.toml";
  in.v_max = 1.0;
  in.gravity = 9.81;
  in.bed_height = 0.1;
  DerivedTimestep d = derive_timestep(in, grains);
  EXPECT_REL(d.k_n_kinetic, 471238.89804, 1e-10);
  EXPECT_REL(d.k_n_overburden, 1604.3358, 1e-7);
  EXPECT_EQ(d.k_n, d.k_n_kinetic);
  EXPECT_REL(d.dt, 3.4906585040e-7, 1e-9);
  EXPECT_REL(d.skin, 4e-4, 1e-12);

  in.bed_height = 0;
  in.bed_area = 1e-4;
  d = derive_timestep(in, grains);
  EXPECT_REL(d.bed_height, 2 * kPi * 1e-4, 1e-12);

  in.dt = 1e-6;  // 10.47 steps per contact, below a minimum of 20
  in.min_steps_per_contact = 20;
  try {
    derive_timestep(in, grains);
    ADD_FAILURE() << "a step of 10 per contact was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inputs.toml: key 'timestep.dt'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace regolith
