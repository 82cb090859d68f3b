// The MASCOT preset (assets/bodies/mascot.toml) dropped on a rigid floor, a plane that stops
// bodies (sim/floor_contact.hpp), in zero gravity and without grains: the lander tests of a
// design before any regolith.
//  - No friction, straight down onto each of the four attitudes of thesis Fig. 6.1 (a face, an
//    edge along and across the motion, a corner: the three last with the feature straight
//    below the centre of mass, so the contact's effective mass is the body's): the rebound speed
//    over the approach speed is the restitution eps_n, for eps 0.2-0.9 at the default 50 steps
//    per contact and at 30, and the lander does not start to turn.
//  - With friction, the box's edge across the motion first, sliding throughout the contact:
//    rigid-body impact theory (Stronge 2000, Impact Mechanics, Ch. 5; Brach 1991, Mechanical
//    Impact Dynamics, Ch. 4) for a contact point at r = (0, 0, -h) from the centre of mass and
//    gross slip with Coulomb's law: the tangential impulse does not change the normal velocity
//    there (r is along the normal), so P_n = M (1 + eps) v_n and
//      tangential impulse  P_t = -kappa mu P_n,
//      rebound spin        w_y = kappa mu h P_n / I_yy = kappa mu (1 + eps) M h v_n / I_yy,
//      rebound speed       v_x' = v_x - kappa mu (1 + eps) v_n,
//    valid while the contact point slides: v_x > kappa mu (1 + eps) v_n (1 + M h^2 / I_yy).
//    kappa = 1 for an impulsive contact. The linear spring-dashpot pulls at the end of its
//    contact (from the moment the dashpot outweighs the spring), and the Coulomb limit follows
//    |F_n| there too, so its tangential impulse is mu int |F_n| dt = kappa mu P_n with
//      kappa = 1 + 2 (eps* - eps) / (1 + eps),
//    eps* the speed ratio when the force turns to a pull, which Schwager & Poschel (2007,
//    Granular Matter 9:465) give in closed form: eps* = exp(-beta t*) |cos w t* -
//    (beta / w) sin w t*| with w t* = pi - atan(2 beta w / (w0^2 - 2 beta^2)), beta = zeta w0,
//    w = w0 sqrt(1 - zeta^2). (kappa = 1.067 at eps = 0.5, 1.002 at 0.9.)
//    The rounded shape is left out: its rounded edge's lowest point is not straight below the
//    centre of mass (the attitudes place the sharp box's edge there), so r is not along n.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/scenario_file.hpp"
#include "io/scenario_reader.hpp"
#include "rigid/rigid_bodies.hpp"
#include "sim/bounce.hpp"
#include "sim/floor_contact.hpp"
#include "sim/setup.hpp"
#include "sim/simulation.hpp"

namespace regolith {
namespace {

std::string v3(const Vec3& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
  return b;
}

std::string full(double x) {  // every digit: the rotation must match the slope's normal
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

struct Drop {
  std::string attitude = "flat";
  std::string shape = "box";
  double eps = 0.5, mu = 0.0;
  Vec3 velocity = Vec3(0, 0, -0.1);  // m/s
  double steps_per_contact = 0;      // 0: the default stiffness (50)
};

struct Rebound {
  Vec3 velocity, spin;  // m/s, rad/s after the contact
  double mass;          // kg
  Mat3 inertia;         // kg m^2, world
  double depth;         // m, the deepest vertex below the centre of mass at t = 0
  int contact_steps;
};

Rebound drop(const Drop& d) {
  const double dt = 1e-5;
  std::string extra;
  if (d.steps_per_contact > 0) {
    // the stiffness for which a flat impact lasts that many steps (floor_contact.hpp)
    const double l = std::log(d.eps);
    const double w = kPi / (d.steps_per_contact * dt);
    extra = "body_k_n = " + std::to_string(10.0 * w * w * (1 + l * l / (kPi * kPi))) + "\n";
  }
  const std::string text = R"(
[simulation]
duration = 0.02
gravity = [0.0, 0.0, 0.0]
[materials.lander]
preset = "aluminium"
restitution_normal = )" + std::to_string(d.eps) +
                           R"(
friction_static = )" + std::to_string(d.mu) +
                           R"(
[timestep]
dt = 1e-5
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "lander"
body_contact = true
)" + extra + R"(
[[bodies]]
name = "mascot"
preset = "mascot"
shape = ")" + d.shape + R"("
material = "lander"
attitude = ")" + d.attitude +
                           R"("
position = [0.0, 0.0, 0.5]
velocity = )" + v3(d.velocity) +
                           "\n";
  testing::ScenarioFile f("lander_floor", text);
  Scenario s = load_scenario(f, {});
  Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  RigidBodies& rb = *sim.bodies();
  // the lowest vertex just above the floor: start there (the scenario's height is a placeholder)
  const FloorContact& fc = sim.floor_contacts().at(0);
  double depth = 0;
  for (const Vec3& v : fc.vertices) depth = std::max(depth, -v.z());
  BodyState st = rb.state(0);
  st.com.z() = depth + 2 * std::abs(d.velocity.z()) * dt * 1.37;  // touches within 3 steps
  rb.set_state(0, st);
  Rebound r{};
  r.mass = rb.spec(0).mass;
  r.inertia = rb.inertia_world(0);
  r.depth = depth;
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    if (fc.touching)
      ++r.contact_steps;
    else if (r.contact_steps > 0)
      break;
  }
  r.velocity = rb.velocity(0);
  r.spin = rb.spin(0);
  return r;
}

TEST(LanderFloor, FrictionlessReboundSpeedIsTheRestitution) {
  for (const char* attitude : {"flat", "edge_parallel", "edge_perpendicular", "corner"})
    for (const char* shape : {"box", "rounded"})
      for (double eps : {0.2, 0.5, 0.9})
        for (double steps : {0.0, 30.0}) {
          // (the rounded shape's edges and corner are not straight below the centre: its flat
          // face only)
          if (std::string(shape) == "rounded" && std::string(attitude) != "flat") continue;
          Drop d;
          d.attitude = attitude;
          d.shape = shape;
          d.eps = eps;
          d.steps_per_contact = steps;
          const Rebound r = drop(d);
          const double ratio = -r.velocity.z() / d.velocity.z();
          std::printf(
              "%-18s %-7s eps %.1f steps %2.0f: ratio %.5f (%+.3f%%), %d contact steps, "
              "spin %.2e rad/s\n",
              attitude, shape, eps, steps, ratio, 100 * (ratio / eps - 1), r.contact_steps,
              r.spin.norm());
          SCOPED_TRACE(std::string(attitude) + " " + shape + " eps " + std::to_string(eps));
          EXPECT_NEAR(ratio, eps, 0.01 * eps);
          // straight down onto a feature below the centre of mass: no turn, no sideways motion
          EXPECT_LT(r.spin.norm(), 1e-6 * std::abs(d.velocity.z()) / r.depth);
          EXPECT_LT(std::hypot(r.velocity.x(), r.velocity.y()), 1e-6 * std::abs(d.velocity.z()));
          // resolved: the default stiffness gives 50 steps a flat contact
          EXPECT_NEAR(r.contact_steps, steps > 0 ? steps : 50.0, 2.0);
        }
}

// Schwager & Poschel (2007, Granular Matter 9:465): the speed ratio of a linear spring-dashpot of
// restitution eps at the moment its force turns to a pull.
double speed_ratio_at_pull(double eps) {
  const double l = std::log(eps), zeta = -l / std::sqrt(kPi * kPi + l * l);
  const double beta = zeta, w = std::sqrt(1 - zeta * zeta);  // (w0 = 1)
  const double wt = kPi - std::atan2(2 * beta * w, 1 - 2 * beta * beta);
  return std::exp(-beta * wt / w) * std::abs(std::cos(wt) - beta / w * std::sin(wt));
}

TEST(LanderFloor, SlidingEdgeImpactSpinsAsRigidBodyImpactTheory) {
  for (double eps : {0.5, 0.9})
    for (double mu : {0.1, 0.3}) {
      Drop d;
      d.attitude = "edge_perpendicular";
      d.eps = eps;
      d.mu = mu;
      const double vn = 0.1;
      d.velocity = Vec3(0.5, 0.0, -vn);
      const Rebound r = drop(d);
      const double iyy = r.inertia(1, 1), m = r.mass, h = r.depth;
      const double kappa = 1 + 2 * (speed_ratio_at_pull(eps) - eps) / (1 + eps);
      ASSERT_GT(d.velocity.x(), kappa * mu * (1 + eps) * vn * (1 + m * h * h / iyy))
          << "not sliding throughout";
      const double spin = kappa * mu * (1 + eps) * m * h * vn / iyy;
      const double vx = d.velocity.x() - kappa * mu * (1 + eps) * vn;
      std::printf(
          "eps %.1f mu %.1f: kappa %.5f, spin %.6f rad/s (theory %.6f, %+.3f%%), v_x "
          "%.6f m/s (theory %.6f), v_z %.6f m/s\n",
          eps, mu, kappa, r.spin.y(), spin, 100 * (r.spin.y() / spin - 1), r.velocity.x(), vx,
          r.velocity.z());
      SCOPED_TRACE("eps " + std::to_string(eps) + " mu " + std::to_string(mu));
      EXPECT_GT(r.spin.y(), 0.0);  // a forward roll
      EXPECT_NEAR(r.spin.y(), spin, 0.01 * spin);
      EXPECT_NEAR(r.velocity.x(), vx, 0.01 * (d.velocity.x() - vx));
      EXPECT_NEAR(r.velocity.z(), eps * vn, 0.01 * eps * vn);
      EXPECT_LT(std::abs(r.spin.x()) + std::abs(r.spin.z()), 1e-6 * spin);
    }
}

}  // namespace
}  // namespace regolith

namespace regolith {
namespace {

// The bounce probes' drops: MASCOT, frictionless at eps = 0.5, moving down at 0.1 m/s over the
// rigid plane through the origin with outward normal n, under `gravity`; `pose` places it
// (position and orientation keys of its [[bodies]] entry).
std::string drop_over_plane(const Vec3& gravity, const Vec3& n, const std::string& pose) {
  return R"(
[simulation]
duration = 0.02
gravity = )" +
         v3(gravity) + R"(
[materials.lander]
preset = "aluminium"
restitution_normal = 0.5
friction_static = 0.0
[timestep]
dt = 1e-5
[[walls]]
name = "plane"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = )" +
         v3(n) + R"(
material = "lander"
body_contact = true
[[bodies]]
name = "mascot"
preset = "mascot"
material = "lander"
)" + pose +
         R"(
velocity = [0.0, 0.0, -0.1]
)";
}

// The bounce probe on the rigid floor: one flat, frictionless drop is one contact phase whose
// eCOR three ways is the restitution (a flat impact: no spin, the speed all normal), whose work
// on the floor is the body's energy loss, and which lasts the contact's 50 steps.
TEST(BounceProbe, FlatDropOnTheFloorIsOnePhaseAtTheRestitution) {
  const double eps = 0.5, dt = 1e-5, vn = 0.1;
  testing::ScenarioFile f("bounce_probe",
                          drop_over_plane(Vec3(0, 0, -1.5e-4), Vec3::UnitZ(),
                                          "attitude = \"flat\"\nposition = [0.0, 0.0, 0.10003]"));
  Scenario s = load_scenario(f, {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  BounceProbe probe("bounce", 0, 1e-3, 0, 0.0, 0.0);
  probe.observe(sim);
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    probe.observe(sim);
  }
  const std::vector<Bounce>& b = probe.record().bounces;
  ASSERT_EQ(b.size(), 1u);
  std::printf(
      "phase: touch %.6f s, %.6f s, eCOR %.6f (speed) %.6f (normal) %.6f (energy), work "
      "%.6e J, loss %.6e J\n",
      b[0].touch_time, b[0].duration(), b[0].speed_ratio(), b[0].normal_ratio, b[0].energy_ratio(),
      b[0].work_on_ground, b[0].body_energy_loss());
  EXPECT_NEAR(b[0].speed_ratio(), eps, 0.01 * eps);
  EXPECT_NEAR(b[0].normal_ratio, eps, 0.01 * eps);
  EXPECT_NEAR(b[0].energy_ratio(), eps, 0.01 * eps);
  EXPECT_NEAR(b[0].velocity_in.z(), -vn, 1e-6 * vn);
  // the kinetic energy lost: (1 - eps^2) M v^2 / 2, all of it work on the floor
  const double lost = (1 - eps * eps) * 0.5 * 10.0 * vn * vn;
  EXPECT_NEAR(b[0].body_energy_loss(), lost, 0.02 * lost);
  EXPECT_NEAR(b[0].work_on_ground, b[0].body_energy_loss(), 1e-9 * lost);
  // the phase: from the first to the last step with force, the 50 steps of the contact
  EXPECT_NEAR(b[0].duration(), 50 * dt, 2 * dt);
  EXPECT_GT(b[0].penetration, 0.0);
  EXPECT_EQ(b[0].ejecta_count, 0.0);
}

// The probe's `normal` on a rigid frictionless slope (a plane tilted by theta about y, normal
// n = (sin theta, 0, cos theta)), the box's bottom face parallel to it, dropped straight down at
// v0, no gravity: the impulse is along n through the centre of mass, so the velocity along n
// is reversed and scaled by eps, the velocity along the slope kept. With n given, ecor_normal is
// eps; with the default n (+z without gravity) it is the vertical ratio of the same rebound,
// -v_out.z / v_in.z = eps cos^2 theta - sin^2 theta.
TEST(BounceProbe, OnASlopeTheNormalRatioIsTakenAlongTheGivenNormal) {
  const double eps = 0.5, theta = 20.0 * kPi / 180.0, v0 = 0.1;
  const Vec3 n(std::sin(theta), 0.0, std::cos(theta));
  testing::ScenarioFile f("bounce_slope",
                          drop_over_plane(Vec3::Zero(), n,
                                          "rotation_axis = [0.0, 1.0, 0.0]\nrotation_angle = " +
                                              full(theta) + "\nposition = " + v3(0.10003 * n)));
  Scenario s = load_scenario(f, {});
  regolith::Setup setup = build_setup(s, 1, {});
  Simulation& sim = *setup.sim;
  BounceProbe along_n("along_n", 0, 1e-3, 0, 0.0, 0.0, 3.0 * n);  // (normalised by the probe)
  BounceProbe vertical("vertical", 0, 1e-3, 0, 0.0, 0.0);
  along_n.observe(sim);
  vertical.observe(sim);
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    along_n.observe(sim);
    vertical.observe(sim);
  }
  const std::vector<Bounce>& a = along_n.record().bounces;
  const std::vector<Bounce>& z = vertical.record().bounces;
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(z.size(), 1u);
  const Vec3 v_in = a[0].velocity_in, v_out = a[0].velocity_out;
  std::printf(
      "slope: v_in (%.6f, %.6f, %.6f), v_out (%.6f, %.6f, %.6f) m/s, eCOR_n %.6f along n, "
      "%.6f along z\n",
      v_in.x(), v_in.y(), v_in.z(), v_out.x(), v_out.y(), v_out.z(), a[0].normal_ratio,
      z[0].normal_ratio);
  EXPECT_NEAR(v_in.z(), -v0, 1e-9);
  EXPECT_NEAR(a[0].normal_ratio, eps, 0.01 * eps);
  const double vertical_ratio = eps * std::cos(theta) * std::cos(theta) -
                                std::sin(theta) * std::sin(theta);  // 0.325 at 20 degrees
  EXPECT_NEAR(z[0].normal_ratio, vertical_ratio, 0.01 * vertical_ratio);
  // frictionless: the velocity along the slope is kept
  const Vec3 along = v_in - v_in.dot(n) * n, along_out = v_out - v_out.dot(n) * n;
  EXPECT_NEAR((along_out - along).norm(), 0.0, 1e-6 * v0);
  EXPECT_NEAR(a[0].spin_out.norm(), 0.0, 1e-6);
}

}  // namespace
}  // namespace regolith
