// The bounce probe's energy books in the one case where each entry has an exact value: MASCOT
// (10 kg, its face first) flying at 0.2 m/s into four layers of 6 x 6 grains (columns of grains
// just touching, at no overlap; the columns 0.5 mm apart), in zero gravity, with elastic contacts
// (eps_n = 1: no dashpot) and no friction or rolling resistance (nothing to dissipate). Then the
// energy the lander loses over the contact phase must be exactly what the grains carry away as
// kinetic energy plus what their contacts with each other hold as elastic energy
// (sim/contact_energy.hpp) when the lander leaves them: the probe's `dissipated` is zero, to the
// integration's error (the leapfrog's energy error over a contact at 30-50 steps is of order
// (dt w)^2 / 8, ~0.1%). The probe's work on the ground, -integral (F.v + T.w) dt, equals the
// loss (the contact force is all that acts on the lander). Like a Newton's cradle, the columns
// have passed the push on and come apart by the time the lander leaves (their elastic energy is
// then ~0, measured -2e-30 J); the second test below checks the elastic energy itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/scenario_file.hpp"
#include "io/scenario_reader.hpp"
#include "rigid/rigid_bodies.hpp"
#include "sim/bounce.hpp"
#include "sim/contact_energy.hpp"
#include "sim/setup.hpp"
#include "sim/simulation.hpp"

namespace regolith {
namespace {

TEST(BounceEnergy, AnElasticFrictionlessImpactLosesToTheGrainsAndTheirSpringsAlone) {
  namespace fs = std::filesystem;
  const double r = 0.01, pitch = 2 * r + 5e-4;  // m: across the columns; along them 2 r
  const fs::path grains =
      fs::temp_directory_path() / ("regolith_bounce_energy_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream f(grains);
    f << "x,y,z,radius,density\n";
    for (int l = 0; l < 4; ++l)
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
          f << (a - 2.5) * pitch << "," << (b - 2.5) * pitch << "," << -r - l * 2 * r << "," << r
            << ",2700\n";
  }
  const std::string text = R"(
[simulation]
duration = 0.1
gravity = [0.0, 0.0, 0.0]
[materials.grain]
density = 2700.0
restitution_normal = 1.0
[materials.lander]
preset = "aluminium"
restitution_normal = 1.0
friction_static = 0.0
[contact]
k_n = 1e4
tangential = "none"
rolling = "none"
[timestep]
dt = 5e-5
[grains]
file = ")" + grains.string() +
                           R"("
file_material = "grain"
[[bodies]]
name = "mascot"
preset = "mascot"
material = "lander"
attitude = "flat"
position = [0.0, 0.0, 0.1005]
velocity = [0.0, 0.0, -0.2]
)";
  testing::ScenarioFile f("bounce_energy", text);
  Scenario s = load_scenario(f, {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  ASSERT_EQ(sim.grains.size(), 144u);
  EXPECT_LT(grain_contact_elastic_energy(sim), 1e-20);  // touching at no overlap at the start
  BounceProbe probe("bounce", 0, 0.01, 0, 0.0, 0.0);
  probe.observe(sim);
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    probe.observe(sim);
  }
  fs::remove(grains);
  const std::vector<Bounce>& b = probe.record().bounces;
  ASSERT_GE(b.size(), 1u);
  const Bounce& p = b[0];
  ASSERT_FALSE(std::isnan(p.leave_time)) << "the lander is still in contact at the end";
  const double loss = p.body_energy_loss();
  std::printf(
      "phase 1 of %zu: %.4f-%.4f s, body loss %.6e J, work %.6e J, grains' gain %.6e J, "
      "elastic gain %.6e J, dissipated %.3e J\n",
      b.size(), p.touch_time, p.leave_time, loss, p.work_on_ground, p.grain_energy_gain(),
      p.elastic_energy_gain(), p.dissipated());
  EXPECT_GT(loss, 0.01 * 0.5 * 10.0 * 0.2 * 0.2);  // the grains took a real share of 0.2 J
  EXPECT_NEAR(p.work_on_ground, loss, 1e-3 * loss);
  EXPECT_NEAR(p.grain_energy_gain() + p.elastic_energy_gain(), loss, 0.01 * loss);
  EXPECT_NEAR(p.dissipated(), 0.0, 0.01 * loss);
}

// grain_contact_elastic_energy against energy conservation: 64 grains on a cubic lattice in a
// periodic box (no walls, zero gravity), pressed together (1.98 cm apart at 2 cm diameters: each
// grain overlaps its six neighbours by 0.2 mm) and set vibrating at ~1 cm/s and 1 rad/s, too little
// for a contact to open (the overlaps swing by ~8 um) or slip. The springs store and return
// energy and nothing dissipates it: Hooke with eps_n = 1, the tangential spring and the sds
// rolling spring with eps = 1 (no dashpots) and friction limits they never reach (mu = 1e3).
// The grains' kinetic energy (translation and rotation) plus the elastic energy of their
// contacts stays at its initial value, to the leapfrog's error: (w dt)^2 / 8 ~ 0.1% of the
// energy that swings between motion and the springs. (Contacts that open are no test: a
// history spring's energy is lost when its contact ends, its Coulomb limit going to zero with
// the normal force.)
TEST(BounceEnergy, ContactElasticEnergyClosesTheBalanceOfConservativeSprings) {
  namespace fs = std::filesystem;
  const double r = 0.01, pitch = 0.0198, box = 4 * pitch;
  const fs::path grains =
      fs::temp_directory_path() / ("regolith_spring_energy_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream f(grains);
    f << "x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n";
    unsigned seed = 7;
    auto u = [&seed] {  // in [-1, 1)
      seed = seed * 1103515245u + 12345u;
      return double((seed >> 8) & 0xffff) / 32768.0 - 1.0;
    };
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          f << (a + 0.5) * pitch << "," << (b + 0.5) * pitch << "," << (c + 0.5) * pitch << "," << r
            << ",2700";
          for (int q = 0; q < 3; ++q) f << "," << 0.01 * u();
          for (int q = 0; q < 3; ++q) f << "," << u();
          f << "\n";
        }
  }
  const std::string text = R"(
[simulation]
duration = 0.2
gravity = [0.0, 0.0, 0.0]
max_initial_overlap = 0.05
[materials.grain]
density = 2700.0
restitution_normal = 1.0
restitution_tangential = 1.0
restitution_rolling = 1.0
friction_static = 1000.0
friction_rolling = 1000.0
[contact]
k_n = 1e4
tangential = "linear_history"
rolling = "sds"
[timestep]
dt = 5e-5
[periodic]
x = [0.0, )" + std::to_string(box) +
                           R"(]
y = [0.0, )" + std::to_string(box) +
                           R"(]
z = [0.0, )" + std::to_string(box) +
                           R"(]
[grains]
file = ")" + grains.string() +
                           R"("
file_material = "grain"
)";
  testing::ScenarioFile f("spring_energy", text);
  Scenario s = load_scenario(f, {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  fs::remove(grains);
  ASSERT_EQ(sim.grains.size(), 64u);
  const auto kinetic = [&] {
    double e = 0;
    for (std::size_t i = 0; i < sim.grains.size(); ++i)
      e += 0.5 * sim.grains.mass[i] * sim.grains.velocity[i].squaredNorm() +
           0.5 * sim.grains.spin[i].squaredNorm() / sim.grains.inv_inertia[i];
    return e;
  };
  // the tangential and rolling springs' part of the elastic energy
  const auto history_springs = [&] {
    const NeighbourList& list = sim.neighbours();
    const HistoryLayout& layout = list.history.layout();
    const PairParams& pp = sim.pair_table()[0];
    double e = 0;
    for (std::size_t k = 0; k < list.pair_count(); ++k) {
      const double* h = list.history.at(k);
      for (int a = 0; a < 3; ++a)
        e += 0.5 * pp.k_t * h[layout.tangential + a] * h[layout.tangential + a] +
             0.5 * pp.k_r * h[layout.rolling + a] * h[layout.rolling + a];
    }
    return e;
  };
  const double kinetic0 = kinetic(), e0 = kinetic0 + grain_contact_elastic_energy(sim);
  double worst = 0, kinetic_min = kinetic0, springs_max = 0;
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    const double e_kin = kinetic();
    kinetic_min = std::min(kinetic_min, e_kin);
    springs_max = std::max(springs_max, history_springs());
    worst = std::max(worst, std::abs(e_kin + grain_contact_elastic_energy(sim) - e0));
  }
  const double swing = kinetic0 - kinetic_min;  // what went from motion into the springs
  std::printf(
      "E0 %.6e J, kinetic %.3e J at the start, %.3e J at the lowest; tangential and "
      "rolling springs up to %.3e J; largest |E - E0| %.3e J (%.2e of the swing)\n",
      e0, kinetic0, kinetic_min, springs_max, worst, worst / swing);
  EXPECT_GT(swing, 0.3 * kinetic0);
  EXPECT_GT(springs_max, 0.05 * kinetic0);  // the tangential and rolling springs took part
  EXPECT_LT(worst, 0.01 * swing);
}

}  // namespace
}  // namespace regolith
