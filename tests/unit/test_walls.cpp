// Closest-point geometry of the analytic walls against hand-computed values, and prescribed
// motion against its analytic derivative.
#include <gtest/gtest.h>

#include <cmath>

#include "walls/wall.hpp"

namespace regolith {
namespace {

Wall at_rest(Wall w) {
  w.move_to(0.0);
  return w;
}

TEST(Walls, PlaneIsAHalfSpace) {
  Wall w;
  w.shape = WallShape::kPlane;
  w.origin0 = Vec3(0, 0, 1);
  w = at_rest(w);
  const SurfacePoint above = w.closest(Vec3(3, 4, 1.5));
  EXPECT_DOUBLE_EQ(above.distance, 0.5);
  EXPECT_TRUE(above.normal.isApprox(Vec3(0, 0, -1)));
  EXPECT_DOUBLE_EQ(w.closest(Vec3(0, 0, 0.8)).distance, -0.2);  // crossed: still pushed back
}

TEST(Walls, RectangleEdgeAndFace) {
  Wall w;
  w.shape = WallShape::kRectangle;
  w.half_length_1 = 1;
  w.half_length_2 = 0.5;
  w = at_rest(w);
  EXPECT_DOUBLE_EQ(w.closest(Vec3(0.2, 0.1, -0.3)).distance, 0.3);  // two-sided face
  const SurfacePoint edge = w.closest(Vec3(1.3, 0, 0.4));           // beyond the edge x = 1
  EXPECT_NEAR(edge.distance, 0.5, 1e-15);
  EXPECT_TRUE(edge.point.isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(edge.normal.isApprox(Vec3(-0.6, 0, -0.8)));
}

TEST(Walls, DiskWithHole) {
  Wall w;
  w.shape = WallShape::kAxisymmetric;
  w.rho0 = 0.1;  // hole
  w.rho1 = 0.5;
  w = at_rest(w);
  EXPECT_NEAR(w.closest(Vec3(0.3, 0, 0.02)).distance, 0.02, 1e-15);  // over the annulus
  const SurfacePoint hole = w.closest(Vec3(0, 0.05, 0.0));           // inside the hole
  EXPECT_NEAR(hole.distance, 0.05, 1e-15);                           // to the inner rim
  EXPECT_TRUE(hole.point.isApprox(Vec3(0, 0.1, 0)));
}

TEST(Walls, CylinderInnerSideAndCone) {
  Wall c;
  c.shape = WallShape::kAxisymmetric;
  c.rho0 = c.rho1 = 0.05;
  c.z1 = 0.2;
  c.side = WallSide::kInner;
  c = at_rest(c);
  const SurfacePoint in = c.closest(Vec3(0.04, 0, 0.1));
  EXPECT_NEAR(in.distance, 0.01, 1e-15);
  EXPECT_TRUE(in.normal.isApprox(Vec3(1, 0, 0)));                       // towards the wall, outward
  EXPECT_NEAR(c.closest(Vec3(0, 0.052, 0.1)).distance, -0.002, 1e-15);  // crossed: pushed back in
  // cone from radius 0.1 at z = 0 to 0 at z = 0.1 (45 degrees): distance from the axis point
  // (0, 0, 0) to the surface is 0.1 / sqrt(2)
  Wall k;
  k.shape = WallShape::kAxisymmetric;
  k.rho0 = 0.1;
  k.rho1 = 0.0;
  k.z1 = 0.1;
  k = at_rest(k);
  EXPECT_NEAR(k.closest(Vec3(0, 0, 0)).distance, 0.1 / std::sqrt(2.0), 1e-12);
}

TEST(Walls, SphereShell) {
  Wall s;
  s.shape = WallShape::kSphereShell;
  s.shell_radius = 1.0;
  s.side = WallSide::kInner;
  s = at_rest(s);
  const SurfacePoint p = s.closest(Vec3(0, 0.6, 0.8 * 0.5));
  EXPECT_NEAR(p.distance, 1.0 - std::hypot(0.6, 0.4), 1e-15);
}

TEST(Walls, OscillationVelocityIsTheDerivativeOfPosition) {
  Wall w;
  w.shape = WallShape::kPlane;
  w.motion.kind = MotionKind::kOscillation;
  w.motion.amplitude = 0.01;
  w.motion.angular_frequency = 93.9;  // rad/s, thesis Sec. 2.3.3
  w.motion.direction = Vec3::UnitZ();
  const double t = 0.0123, h = 1e-7;
  w.move_to(t + h);
  const double z1 = w.origin.z();
  w.move_to(t - h);
  const double z0 = w.origin.z();
  w.move_to(t);
  EXPECT_NEAR(w.linear_velocity.z(), (z1 - z0) / (2 * h), 1e-7);
  EXPECT_NEAR(w.origin.z(), 0.01 * std::sin(93.9 * t), 1e-15);
  EXPECT_NEAR(w.displacement_bound(0, t), std::abs(w.origin.z()), 1e-15);
}

TEST(Walls, RotationMovesSurfaceRigidly) {
  Wall w;
  w.shape = WallShape::kRectangle;
  w.half_length_1 = w.half_length_2 = 0.1;
  w.origin0 = Vec3(1, 0, 0);
  w.motion.kind = MotionKind::kRotation;
  w.motion.axis = Vec3::UnitZ();
  w.motion.angular_velocity = kPi / 2;  // a quarter turn per second
  w.move_to(1.0);
  EXPECT_TRUE(w.origin.isApprox(Vec3(0, 1, 0), 1e-12));
  EXPECT_TRUE(w.velocity_at(w.origin).isApprox(Vec3(-kPi / 2, 0, 0), 1e-12));
  EXPECT_GE(w.displacement_bound(0, 1.0), (w.origin - w.origin0).norm());
}

}  // namespace
}  // namespace regolith
