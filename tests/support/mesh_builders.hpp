// Meshes generated in the tests: a cube with gridded faces, and a geodesic sphere fine enough
// to stand for a real body or container (~1e4 triangles).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>

#include "walls/mesh.hpp"

namespace regolith::testing {

// Cube of side a centred at the origin, each face an n x n grid of squares split in two.
inline TriangleMesh grid_cube(double a, int n) {
  TriangleMesh m;
  m.source = "grid_cube";
  std::map<std::array<long, 3>, std::uint32_t> index;
  auto vertex = [&](std::array<long, 3> k) {  // integer lattice coordinates in [0, n]
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    const std::uint32_t i = m.vertices.size();
    m.vertices.emplace_back(a * (double(k[0]) / n - 0.5), a * (double(k[1]) / n - 0.5),
                            a * (double(k[2]) / n - 0.5));
    index[k] = i;
    return i;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<long, 3> k{};
            k[axis] = side * n;
            k[u] = i + di;
            k[v] = j + dj;
            return vertex(k);
          };
          const std::uint32_t a00 = corner(0, 0), a10 = corner(1, 0), a11 = corner(1, 1),
                              a01 = corner(0, 1);
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis
          if (side == 1) {
            m.triangles.push_back({a00, a10, a11});
            m.triangles.push_back({a00, a11, a01});
          } else {
            m.triangles.push_back({a00, a11, a10});
            m.triangles.push_back({a00, a01, a11});
          }
        }
    }
  return m;
}

// Sphere of radius r about `centre`: each face of an icosahedron cut into k^2 triangles, the
// vertices pushed out onto the sphere; 20 k^2 triangles, wound outward.
inline TriangleMesh geodesic_sphere(double r, int k, const Vec3& centre = Vec3::Zero()) {
  TriangleMesh m;
  m.source = "geodesic_sphere";
  const double phi = 0.5 * (1 + std::sqrt(5.0));
  const Vec3 ico[12] = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                        {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                        {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // a lattice point of a face, keyed by its exact position on the icosahedron's surface (shared
  // edges give the same point from both faces up to rounding, hence the rounded key)
  std::map<std::tuple<long, long, long>, std::uint32_t> index;
  auto vertex = [&](const Vec3& p) {
    const auto key = std::make_tuple(std::lround(p.x() * 1e9), std::lround(p.y() * 1e9),
                                     std::lround(p.z() * 1e9));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const std::uint32_t i = std::uint32_t(m.vertices.size());
    m.vertices.push_back(centre + r * p.normalized());
    index[key] = i;
    return i;
  };
  for (const auto& f : faces) {
    const Vec3 a = ico[f[0]], b = ico[f[1]], c = ico[f[2]];
    auto at = [&](int i, int j) {
      return vertex(a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k));
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < k) m.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

}  // namespace regolith::testing
