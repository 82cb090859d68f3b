#include "walls/wall.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "walls/mesh_contact.hpp"

namespace regolith {

void Wall::move_to(double t) {
  origin = origin0;
  frame = frame0;
  linear_velocity.setZero();
  angular_velocity.setZero();
  switch (motion.kind) {
    case MotionKind::kFixed:
      break;
    case MotionKind::kConstantVelocity:
      origin = origin0 + motion.velocity * t;
      linear_velocity = motion.velocity;
      break;
    case MotionKind::kOscillation: {
      const double arg = motion.angular_frequency * t + motion.phase;
      origin = origin0 + motion.amplitude * std::sin(arg) * motion.direction;
      linear_velocity =
          motion.amplitude * motion.angular_frequency * std::cos(arg) * motion.direction;
      break;
    }
    case MotionKind::kRotation: {
      const Mat3 r = Eigen::AngleAxisd(motion.angular_velocity * t, motion.axis).toRotationMatrix();
      origin = motion.axis_point + r * (origin0 - motion.axis_point);
      frame = r * frame0;
      angular_velocity = motion.angular_velocity * motion.axis;
      linear_velocity = angular_velocity.cross(origin - motion.axis_point);
      break;
    }
  }
}

namespace {

// Closest point on the 2-D segment a-b to q; returns the parameter in [0,1].
double closest_on_segment(double qx, double qy, double ax, double ay, double bx, double by,
                          double& cx, double& cy) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double s = len2 > 0 ? ((qx - ax) * dx + (qy - ay) * dy) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  cx = ax + s * dx;
  cy = ay + s * dy;
  return s;
}

}  // namespace

SurfacePoint Wall::closest(const Vec3& x) const {
  const Vec3 local = frame.transpose() * (x - origin);
  SurfacePoint sp;
  switch (shape) {
    case WallShape::kPlane: {
      const Vec3 e3 = frame.col(2);
      sp.distance = local.z();
      sp.point = x - local.z() * e3;
      sp.normal = -e3;
      return sp;
    }
    case WallShape::kRectangle: {
      const Vec3 c(std::clamp(local.x(), -half_length_1, half_length_1),
                   std::clamp(local.y(), -half_length_2, half_length_2), 0.0);
      sp.point = origin + frame * c;
      sp.boundary = std::abs(c.x()) == half_length_1 || std::abs(c.y()) == half_length_2;
      break;
    }
    case WallShape::kAxisymmetric: {
      const double rho = std::hypot(local.x(), local.y());
      double crho, cz;
      const double s = closest_on_segment(rho, local.z(), rho0, z0, rho1, z1, crho, cz);
      const Vec3 radial = rho > 0 ? Vec3(local.x() / rho, local.y() / rho, 0.0) : Vec3::UnitX();
      sp.point = origin + frame * (crho * radial + Vec3(0, 0, cz));
      // an end of the profile off the axis is a rim (on the axis, a disk's centre or a cone's
      // apex, the surface goes on)
      sp.boundary = (s == 0.0 && rho0 > 0) || (s == 1.0 && rho1 > 0);
      if (side != WallSide::kBoth && s > 0.0 && s < 1.0) {
        // One-sided: signed distance along the profile normal pointing to the grains' side.
        double nrho = z1 - z0, nz = -(rho1 - rho0);  // outward normal of the profile
        const double len = std::hypot(nrho, nz);
        nrho /= len;
        nz /= len;
        if (side == WallSide::kInner) {
          nrho = -nrho;
          nz = -nz;
        }
        sp.distance = (rho - crho) * nrho + (local.z() - cz) * nz;
        sp.normal = -(frame * (nrho * radial + Vec3(0, 0, nz)));
        return sp;
      }
      break;
    }
    case WallShape::kSphereShell: {
      const double r = local.norm();
      const Vec3 dir = r > 0 ? Vec3(local / r) : Vec3::UnitZ();
      sp.point = origin + frame * (shell_radius * dir);
      if (side != WallSide::kBoth) {
        const Vec3 outward = frame * dir;
        const double sign = side == WallSide::kOuter ? 1.0 : -1.0;
        sp.distance = sign * (r - shell_radius);
        sp.normal = -sign * outward;
        return sp;
      }
      break;
    }
    case WallShape::kMesh: {
      const MeshContactPoint c = mesh_closest_point(*mesh, local);
      sp.point = origin + frame * c.point;
      sp.distance = c.distance;
      sp.normal = frame * c.normal;
      return sp;
    }
  }
  const Vec3 d = sp.point - x;
  sp.distance = d.norm();
  sp.normal = sp.distance > 0 ? Vec3(d / sp.distance) : Vec3(-frame.col(2));
  return sp;
}

double Wall::extent() const {
  switch (shape) {
    case WallShape::kPlane:
      return std::numeric_limits<double>::infinity();
    case WallShape::kRectangle:
      return std::hypot(half_length_1, half_length_2);
    case WallShape::kAxisymmetric:
      return std::max(std::hypot(rho0, z0), std::hypot(rho1, z1));
    case WallShape::kSphereShell:
      return shell_radius;
    case WallShape::kMesh:
      return mesh->centre.norm() + mesh->radius;
  }
  return std::numeric_limits<double>::infinity();
}

double Wall::displacement_bound(double t0, double t1) const {
  switch (motion.kind) {
    case MotionKind::kFixed:
      return 0.0;
    case MotionKind::kConstantVelocity:
      return motion.velocity.norm() * std::abs(t1 - t0);
    case MotionKind::kOscillation: {
      const double a0 = std::sin(motion.angular_frequency * t0 + motion.phase);
      const double a1 = std::sin(motion.angular_frequency * t1 + motion.phase);
      // the wall only translates along `direction`: the skin criterion needs exactly this
      return motion.amplitude * std::abs(a1 - a0);
    }
    case MotionKind::kRotation: {
      const double angle = std::abs(motion.angular_velocity * (t1 - t0));
      const double reach = (origin0 - motion.axis_point).norm() + extent();
      return std::min(angle, 2.0) * reach;
    }
  }
  return 0.0;
}

// Along the profile segment of a surface of revolution both the circle's centre height and its
// radius change linearly, so the lowest point lies on a rim; a circle of radius rho in the plane
// of the frame's e1, e2 reaches rho |(e1.z, e2.z)| below its centre.
double Wall::lowest_z() const {
  const Vec3 e1 = frame.col(0), e2 = frame.col(1), e3 = frame.col(2);
  switch (shape) {
    case WallShape::kMesh: {
      double z = std::numeric_limits<double>::infinity();
      for (const Vec3& v : mesh->mesh.vertices) z = std::min(z, (origin + frame * v).z());
      return z;
    }
    case WallShape::kSphereShell:
      return origin.z() - shell_radius;
    case WallShape::kRectangle:
      return origin.z() - half_length_1 * std::abs(e1.z()) - half_length_2 * std::abs(e2.z());
    case WallShape::kAxisymmetric: {
      const double tilt = std::hypot(e1.z(), e2.z());
      return std::min(origin.z() + z0 * e3.z() - rho0 * tilt,
                      origin.z() + z1 * e3.z() - rho1 * tilt);
    }
    case WallShape::kPlane:
      break;
  }
  return -std::numeric_limits<double>::infinity();
}

}  // namespace regolith
