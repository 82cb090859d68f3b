#include "walls/mesh_grid.hpp"

#include <cmath>

namespace regolith {

MeshGrid build_mesh_grid(const TriangleMesh& mesh) {
  MeshGrid g;
  const std::size_t nt = mesh.triangles.size();
  g.triangle_cells.resize(nt);
  if (nt == 0) {
    g.cell_start.assign(2, 0);
    return g;
  }
  const auto& v = mesh.vertices;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  double mean_side = 0;  // m, mean longest side of the triangles' bounding boxes
  for (const auto& tri : mesh.triangles) {
    const Vec3 tlo = v[tri[0]].cwiseMin(v[tri[1]]).cwiseMin(v[tri[2]]);
    const Vec3 thi = v[tri[0]].cwiseMax(v[tri[1]]).cwiseMax(v[tri[2]]);
    lo = lo.cwiseMin(tlo);
    hi = hi.cwiseMax(thi);
    mean_side += (thi - tlo).maxCoeff() / double(nt);
  }
  const Vec3 extent = hi - lo;
  double h = mean_side > 0 ? mean_side : std::max(extent.maxCoeff(), 1.0);
  auto cells_along = [&](int d, double edge) { return std::max(1.0, std::ceil(extent[d] / edge)); };
  auto cells = [&](double edge) {
    return cells_along(0, edge) * cells_along(1, edge) * cells_along(2, edge);
  };
  const double max_cells = 8.0 * double(nt) + 64;
  while (cells(h) > max_cells) h *= 1.25;
  g.lo = lo;
  g.cell = h;
  for (int d = 0; d < 3; ++d) g.dims[d] = std::int32_t(cells_along(d, h));

  // each triangle in every cell of its bounding box: count, then fill in triangle order (so the
  // triangles of a cell come ascending)
  const std::size_t n_cells = g.index(0, 0, g.dims[2]);
  g.cell_start.assign(n_cells + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 tlo = v[tri[0]].cwiseMin(v[tri[1]]).cwiseMin(v[tri[2]]);
    const Vec3 thi = v[tri[0]].cwiseMax(v[tri[1]]).cwiseMax(v[tri[2]]);
    auto& r = g.triangle_cells[t];
    for (int d = 0; d < 3; ++d) {
      r[d] = g.cell_of(tlo[d], d);
      r[3 + d] = g.cell_of(thi[d], d);
    }
    for (std::int32_t k = r[2]; k <= r[5]; ++k)
      for (std::int32_t j = r[1]; j <= r[4]; ++j)
        for (std::int32_t i = r[0]; i <= r[3]; ++i) ++g.cell_start[g.index(i, j, k) + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.cell_triangle.resize(g.cell_start[n_cells]);
  std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& r = g.triangle_cells[t];
    for (std::int32_t k = r[2]; k <= r[5]; ++k)
      for (std::int32_t j = r[1]; j <= r[4]; ++j)
        for (std::int32_t i = r[0]; i <= r[3]; ++i)
          g.cell_triangle[fill[g.index(i, j, k)]++] = std::uint32_t(t);
  }
  return g;
}

}  // namespace regolith
