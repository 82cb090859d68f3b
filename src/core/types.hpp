// Basic numeric types shared by every stage of a step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace regolith {

using Vec3 = Eigen::Vector3d;  // SI units unless the name says otherwise
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kStandardGravity = 9.80665;  // m/s^2, "1 g"

}  // namespace regolith
