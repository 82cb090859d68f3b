// Analytic walls: primitives with a pose that follows a prescribed motion. Each primitive answers
// one question, "where is my surface closest to this point?", and the grain-wall contact pass
// (walls/wall_contacts.hpp) turns the answer into a contact with the common contact law.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../core/types.hpp"

namespace regolith {

enum class WallShape {
  kPlane,         // infinite half-space; grains live on the +normal side
  kRectangle,     // finite thin plate, two-sided
  kAxisymmetric,  // surface of revolution of a segment (disk, annulus, cylinder, cone)
  kSphereShell,   // spherical shell
  kMesh,          // triangle mesh (walls/mesh_contact.hpp), contacts by the mesh pass
};

struct MeshGeometry;

// Which side of a surface grains may occupy. Two-sided surfaces push a grain away from
// whichever side it touches; one-sided surfaces push a grain that crossed them back.
enum class WallSide { kBoth, kInner, kOuter };

enum class MotionKind { kFixed, kConstantVelocity, kOscillation, kRotation };

struct WallMotion {
  MotionKind kind = MotionKind::kFixed;
  Vec3 velocity = Vec3::Zero();    // m/s (constant_velocity)
  Vec3 direction = Vec3::UnitZ();  // unit (oscillation)
  double amplitude = 0;            // m (oscillation)
  double angular_frequency = 0;    // rad/s (oscillation): x = A sin(w t + phase)
  double phase = 0;                // rad (oscillation)
  Vec3 axis = Vec3::UnitZ();       // unit (rotation)
  Vec3 axis_point = Vec3::Zero();  // m, a point on the rotation axis
  double angular_velocity = 0;     // rad/s (rotation)
};

// Closest point of a wall surface to a point.
struct SurfacePoint {
  Vec3 point;       // m, on the surface
  Vec3 normal;      // unit, from the query point towards the surface (the contact normal)
  double distance;  // m, from the query point to the surface; negative once a one-sided
                    // surface has been crossed
  // The point lies where the primitive ends: on an edge or corner of a rectangle, on a rim of a
  // disk, annulus, cylinder or cone. There it may be no local minimum of the distance to a
  // surface the wall is part of (walls/wall_groups.hpp).
  bool boundary = false;
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::kPlane;
  WallSide side = WallSide::kBoth;
  std::uint16_t material = 0;
  WallMotion motion;

  // Geometry in the wall frame (columns e1, e2, e3 of `frame0`; e3 is the plane normal or the
  // axis of revolution), placed at origin0 at t = 0.
  Vec3 origin0 = Vec3::Zero();
  Mat3 frame0 = Mat3::Identity();
  double half_length_1 = 0, half_length_2 = 0;  // m, rectangle half extents along e1, e2
  // Axisymmetric profile: segment from (rho0, z0) to (rho1, z1), rho radial, z along e3.
  double rho0 = 0, z0 = 0, rho1 = 0, z1 = 0;
  double shell_radius = 0;                   // m
  std::shared_ptr<const MeshGeometry> mesh;  // kMesh: triangles in the wall frame

  // Rigid body the wall belongs to (index into the run's bodies), or -1 for a wall that follows
  // `motion`. A body's walls are placed by `place` from the body's pose instead of `move_to`.
  int body = -1;
  double inv_mass = 0;  // 1/kg of the body, for the grain-wall reduced mass; 0 = infinite mass
  // Surface group of a wall of prescribed motion, or -1: analytic walls with the same group >= 0
  // (and all of one body's) act as one surface, with one contact per feature where they meet
  // (walls/wall_groups.hpp).
  int group = -1;
  // A fixed plane that also stops dynamic bodies' closed meshes (sim/floor_contact.hpp), at the
  // normal stiffness body_k_n (N/m; 0 = derived from each body's mass and the step).
  bool body_contact = false;
  double body_k_n = 0;

  // Current pose and velocity field, set by `move_to(t)`.
  Vec3 origin = Vec3::Zero();
  Mat3 frame = Mat3::Identity();
  Vec3 linear_velocity = Vec3::Zero();   // m/s of the point `origin`
  Vec3 angular_velocity = Vec3::Zero();  // rad/s

  // Sets the pose at time t (analytic in t, so no drift accumulates over a long run).
  void move_to(double t);
  // Sets the pose of a body's wall: the body has moved rigidly from its centre of mass com0 at
  // t = 0 (where origin0, frame0 were given) to com, rotated by R, moving with v and spin w.
  void place(const Vec3& com0, const Vec3& com, const Mat3& R, const Vec3& v, const Vec3& w) {
    origin = com + R * (origin0 - com0);
    frame = R * frame0;
    linear_velocity = v + w.cross(origin - com);
    angular_velocity = w;
  }
  // Velocity of the wall material at a point (m/s).
  Vec3 velocity_at(const Vec3& x) const {
    return linear_velocity + angular_velocity.cross(x - origin);
  }
  // Closest surface point to x in the current pose (a mesh: by visiting every triangle; the
  // contact passes use the mesh's hierarchy instead).
  SurfacePoint closest(const Vec3& x) const;
  // Height (z, m) of the surface's lowest point in the current pose, exactly for every shape:
  // a mesh's lowest vertex, a sphere's bottom, a rectangle's lowest corner, and for a surface
  // of revolution the lowest point of its two rim circles (-infinity for a plane).
  double lowest_z() const;
  // Radius of a sphere about `origin` containing the surface (infinite for a plane).
  double extent() const;
  // An upper bound on how far any surface point moves between times t0 and t1 (m).
  double displacement_bound(double t0, double t1) const;
  // Whether the wall is a fixed plane whose normal has no component along the axes marked in
  // `along` (the periodic ones): a translation along them leaves it where it was.
  bool fixed_plane_across(const std::array<bool, 3>& along) const {
    if (shape != WallShape::kPlane || motion.kind != MotionKind::kFixed) return false;
    for (int a = 0; a < 3; ++a)
      if (along[a] && std::abs(frame0(a, 2)) >= 1e-12) return false;
    return true;
  }
};

}  // namespace regolith
