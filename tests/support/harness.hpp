// Small builders shared by the physics tests: one material, a few grains, a few walls.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "granular/contact_law.hpp"
#include "granular/material.hpp"
#include "sim/simulation.hpp"
#include "walls/wall.hpp"

namespace regolith::testing {

inline Material material(double eps_n, double eps_t, double mu_s, double mu_r = 0,
                         double density = 2500) {
  Material m;
  m.name = "test";
  m.density = density;
  m.restitution_normal = eps_n;
  m.restitution_tangential = eps_t;
  m.friction_static = mu_s;
  m.friction_rolling = mu_r;
  return m;
}

inline ContactSettings contact(double k_n, TangentialModel tm = TangentialModel::kLinearHistory,
                               RollingModel rm = RollingModel::kNone,
                               TwistingModel wm = TwistingModel::kNone) {
  ContactSettings c;
  c.k_n = k_n;
  c.models.tangential = tm;
  c.models.rolling = rm;
  c.models.twisting = wm;
  return c;
}

inline Wall floor_plane(double z = 0.0) {
  Wall w;
  w.name = "floor";
  w.shape = WallShape::kPlane;
  w.origin0 = Vec3(0, 0, z);
  return w;
}

// A rigid body of given mass, centre of mass and isotropic moment of inertia (kg m^2).
inline BodySpec body(const char* name, double mass, const Vec3& com, double moment) {
  BodySpec b;
  b.name = name;
  b.mass = mass;
  b.com = com;
  b.inertia = Mat3::Identity() * moment;
  return b;
}

// The outer shell of radius r about `com`, as the wall of body `body` (a ball of a body).
inline Wall shell_wall(const char* name, int body, double r, const Vec3& com) {
  Wall w;
  w.name = name;
  w.body = body;
  w.shape = WallShape::kSphereShell;
  w.side = WallSide::kOuter;
  w.shell_radius = r;
  w.origin0 = com;
  return w;
}

inline SimulationSettings settings(double dt, Vec3 gravity = Vec3::Zero(), double skin = 1e-3,
                                   int threads = 1) {
  SimulationSettings s;
  s.dt = dt;
  s.gravity = gravity;
  s.skin = skin;
  s.threads = threads;
  return s;
}

// The closed form of the duration of a linear spring-dashpot contact, the tests' oracle (not the
// code under test): the damped oscillator x'' + (C/mu) x' + (k/mu) x = 0 with
// C = -2 ln(eps) sqrt(k mu / (pi^2 + ln^2 eps)) has the damped frequency
// w_d = sqrt(k/mu - C^2/(4 mu^2)), and the contact lasts half its period, pi / w_d.
inline double expected_duration(double k, double mu, double eps) {
  const double l = std::log(eps);
  const double c = -2 * l * std::sqrt(k * mu / (kPi * kPi + l * l));
  return kPi / std::sqrt(k / mu - c * c / (4 * mu * mu));
}

// Relative velocity of two grains along the line of centres (positive = separating).
inline double separation_speed(const Particles& p, int i, int j) {
  const Vec3 n = (p.position[j] - p.position[i]).normalized();
  return (p.velocity[j] - p.velocity[i]).dot(n);
}

// Two runs' grains, slot for slot, to the bit: positions, velocities, spins and forces.
inline void expect_grains_bit_identical(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  const std::size_t bytes = a.size() * sizeof(Vec3);
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.spin.data(), b.spin.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.force.data(), b.force.data(), bytes), 0);
}

}  // namespace regolith::testing
