// Spherical grains stored as a structure of arrays: one flat array per quantity, indexed by
// particle slot. `id` is the user-visible identity, stable for the whole run; slots are not:
// grains are kept in memory order along the neighbour list's slabs (granular/neighbour_list.hpp,
// sort_spatially) and re-sorted now and then during a run (Simulation::resort), so everything
// user-facing (output rows, probes, contact records) goes through the ids.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "../core/state_archive.hpp"
#include "../core/types.hpp"
#include "pair_geometry.hpp"

namespace regolith {

struct Particles {
  // per-grain state, (n,3) or (n)
  std::vector<Vec3> position;  // m
  std::vector<Vec3> velocity;  // m/s
  std::vector<Vec3> spin;      // angular velocity, rad/s
  std::vector<Vec3> force;     // N, from the last force pass
  std::vector<Vec3> torque;    // N m, about the grain centre, from the last force pass
  std::vector<Image> image;    // periods crossed along each periodic axis (pair_geometry.hpp)
  // per-grain constants
  std::vector<double> radius;       // m
  std::vector<double> mass;         // kg
  std::vector<double> inv_mass;     // 1/kg
  std::vector<double> inv_inertia;  // 1/(kg m^2), solid sphere I = 2/5 m r^2
  std::vector<std::uint16_t> material;
  std::vector<std::int64_t> id;

  std::size_t size() const { return radius.size(); }
  // A fixed grain (glued: at rest, infinite mass and inertia) has inverse mass and inertia 0; its
  // `mass` stays that of its volume (what a kinetic-energy or weight sum reads, times v = 0).
  // It feels no walls and no other fixed grain; a grain against it sees an immovable sphere.
  bool fixed(std::size_t i) const { return inv_mass[i] == 0; }
  // Moves every grain into a periodic box, counting the periods crossed in `image`; true if a
  // grain moved (PeriodicBox::wrap).
  bool wrap_into(const PeriodicBox& box) {
    if (!box.any()) return false;
    bool moved = false;
    for (std::size_t i = 0; i < size(); ++i) moved = box.wrap(position[i], image[i]) || moved;
    return moved;
  }
  void fix(std::size_t i) {
    velocity[i].setZero();
    spin[i].setZero();
    inv_mass[i] = 0;
    inv_inertia[i] = 0;
  }
  // Whether every array has size() entries.
  bool consistent() const;
  // Every array, under its name (a checkpoint's /grains).
  void serialize(StateArchive& ar);

  // Appends one solid sphere of uniform density (kg/m^3).
  void add(std::int64_t grain_id, const Vec3& x, const Vec3& v, const Vec3& w, double r,
           double density, std::uint16_t mat) {
    const double m = density * 4.0 / 3.0 * kPi * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    spin.push_back(w);
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    image.push_back(Image::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * r * r));
    material.push_back(mat);
    id.push_back(grain_id);
  }

  void reserve(std::size_t n) {
    position.reserve(n);
    velocity.reserve(n);
    spin.reserve(n);
    force.reserve(n);
    torque.reserve(n);
    image.reserve(n);
    radius.reserve(n);
    mass.reserve(n);
    inv_mass.reserve(n);
    inv_inertia.reserve(n);
    material.reserve(n);
    id.reserve(n);
  }

  // Reorders every array: new slot k holds the grain of old slot perm[k]. In place, array by
  // array, through one scratch array per element type (24 bytes a grain at most beside the
  // grains' own 162), not a second copy of the grains.
  void permute(const std::vector<std::uint32_t>& perm) {
    permute_arrays(perm, position, velocity, spin, force, torque);
    permute_arrays(perm, radius, mass, inv_mass, inv_inertia);
    permute_arrays(perm, image);
    permute_arrays(perm, material);
    permute_arrays(perm, id);
  }

  // a[k] = a_old[perm[k]] for each array given, all of element type T.
  template <class T, class... Arrays>
  static void permute_arrays(const std::vector<std::uint32_t>& perm, std::vector<T>& first,
                             Arrays&... rest) {
    std::vector<T> scratch(perm.size());
    for (std::vector<T>* a : {&first, &rest...}) {
      for (std::size_t k = 0; k < perm.size(); ++k) scratch[k] = (*a)[perm[k]];
      std::swap(*a, scratch);  // scratch now holds the old array, to be overwritten next
    }
  }
};

}  // namespace regolith
