// The space grains live in: open, or periodic along any of x, y, z between given bounds. The
// displacement from grain i to grain j and the velocity of j relative to i are asked for here
// alone (the pair pass and the neighbour list), so the contact kernel and the lists do not know
// whether a pair meets across a periodic face.
//
// Periodic axes follow the minimum-image convention (Allen & Tildesley, Computer Simulation of
// Liquids, 2nd ed. 2017, Sec. 1.6.3): of a grain's images, a pair interacts through the nearest.
// That is the one image within reach as long as each periodic length is at least twice the
// interaction range (2 r_max + skin), which the scenario reader enforces. Grains are wrapped back
// into the box when the neighbour list is rebuilt (as LAMMPS remaps atoms at re-neighbouring),
// so between rebuilds a grain may stand outside the box by up to half the skin; the image
// test below holds for any |d| < 1.5 L.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "../core/types.hpp"

namespace regolith {

using Image = Eigen::Matrix<std::int32_t, 3, 1>;  // periods crossed along x, y, z

struct PeriodicBox {
  std::array<bool, 3> periodic{false, false, false};
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // m, bounds along the periodic axes

  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
  double length(int axis) const { return hi[axis] - lo[axis]; }
  // m: position + image L, the trajectory a grain would follow in open space
  Vec3 unwrapped(const Vec3& x, const Image& image) const {
    Vec3 u = x;
    for (int a = 0; a < 3; ++a)
      if (periodic[a]) u[a] += image[a] * length(a);
    return u;
  }
  // Moves x into [lo, hi) along each periodic axis, counting the periods crossed in `image`;
  // true if x moved.
  bool wrap(Vec3& x, Image& image) const {
    bool moved = false;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double L = length(a);
      if (x[a] >= lo[a] && x[a] < hi[a]) continue;
      const double k = std::floor((x[a] - lo[a]) / L);
      x[a] -= k * L;
      if (x[a] >= hi[a]) x[a] -= L;  // (round-off at the upper face)
      if (x[a] < lo[a]) x[a] = lo[a];
      image[a] += static_cast<std::int32_t>(k);
      moved = true;
    }
    return moved;
  }
};

// The pair geometry of a box: the plain difference in open space; along periodic axes, the
// nearest image. An open run pays one well-predicted test a pair (`periodic` false), and the
// box's lengths are read only in a periodic one.
struct PairSpace {
  bool periodic = false;
  Vec3 length = Vec3::Zero();  // m, periodic lengths (0 along open axes)
  Vec3 half = Vec3::Constant(std::numeric_limits<double>::infinity());  // m, L/2 or infinity

  PairSpace() = default;
  explicit PairSpace(const PeriodicBox& box) : periodic(box.any()) {
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) {
        length[a] = box.length(a);
        half[a] = 0.5 * length[a];
      }
  }
  // m, from x_i to the nearest image of x_j
  Vec3 displacement(const Vec3& x_i, const Vec3& x_j) const {
    Vec3 d = x_j - x_i;
    if (periodic) nearest_image(d);
    return d;
  }
  // d (m) to its nearest image: an open axis has half-length infinity, so it never moves
  void nearest_image(Vec3& d) const {
    for (int a = 0; a < 3; ++a) {
      if (d[a] > half[a])
        d[a] -= length[a];
      else if (d[a] < -half[a])
        d[a] += length[a];
    }
  }
  // m/s, v_j - v_i (an image across a sliding, Lees-Edwards boundary would add the boundary's
  // velocity here)
  static Vec3 relative_velocity(const Vec3& v_i, const Vec3& v_j) { return v_j - v_i; }
};

}  // namespace regolith
