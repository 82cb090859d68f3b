#include "walls/mesh_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace regolith {

std::shared_ptr<const MeshGeometry> build_mesh_geometry(TriangleMesh mesh, int grain_side) {
  auto g = std::make_shared<MeshGeometry>();
  const std::size_t nt = mesh.triangles.size(), nv = mesh.vertices.size();
  const auto& v = mesh.vertices;
  g->normal.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    g->normal[t] = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).normalized();
  }
  // Neighbours across each edge: load_mesh guarantees at most two triangles per edge, traversing
  // it in opposite directions.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> directed;
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      directed[{mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]}] = {std::uint32_t(t), k};
  g->neighbour.assign(nt, {-1, -1, -1});
  g->edge_class.assign(nt, {EdgeClass::kBoundary, EdgeClass::kBoundary, EdgeClass::kBoundary});
  bool closed = nt > 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const auto it = directed.find({tri[(k + 1) % 3], tri[k]});
      if (it == directed.end()) {
        closed = false;
        continue;
      }
      const std::uint32_t u = it->second.first;
      g->neighbour[t][k] = std::int32_t(u);
      const auto& other = mesh.triangles[u];
      const std::uint32_t far = other[(it->second.second + 2) % 3];
      const double side = g->normal[t].dot(v[far] - v[tri[k]]);
      if (g->normal[t].cross(g->normal[u]).norm() < 1e-9 && g->normal[t].dot(g->normal[u]) > 0)
        g->edge_class[t][k] = EdgeClass::kFlat;  // normals within 1e-9 rad
      else
        g->edge_class[t][k] = side < 0 ? EdgeClass::kConvex : EdgeClass::kConcave;
    }
  }
  g->closed = closed;
  g->grain_side = grain_side == 2 ? (closed ? 1 : 0) : grain_side;
  g->vertex_start.assign(nv + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t i : tri) ++g->vertex_start[i + 1];
  for (std::size_t i = 0; i < nv; ++i) g->vertex_start[i + 1] += g->vertex_start[i];
  g->vertex_triangles.resize(g->vertex_start[nv]);
  {
    std::vector<std::uint32_t> fill(g->vertex_start.begin(), g->vertex_start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (std::uint32_t i : mesh.triangles[t]) g->vertex_triangles[fill[i]++] = std::uint32_t(t);
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  g->centre = 0.5 * (lo + hi);
  for (const Vec3& p : v) g->radius = std::max(g->radius, (p - g->centre).norm());

  g->grid = build_mesh_grid(mesh);
  g->mesh = std::move(mesh);
  return g;
}

namespace {

enum class Feature : std::uint8_t { kFace, kEdge, kVertex };

struct Closest {
  Vec3 point;
  double distance;
  Feature feature;
  int index;  // edge k = (v_k, v_k+1) or vertex k of the triangle
};

// Closest point of triangle (a, b, c) to p, with the Voronoi region it lies in: the algorithm of
// Ericson, "Real-Time Collision Detection" (2005), Sec. 5.1.5, by barycentric region tests.
Closest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 0, Feature::kVertex, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 0, Feature::kVertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + (d1 / (d1 - d3)) * ab, 0, Feature::kEdge, 0};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 0, Feature::kVertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + (d2 / (d2 - d6)) * ac, 0, Feature::kEdge, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), 0, Feature::kEdge, 1};
  return {Vec3::Zero(), 0, Feature::kFace, 0};  // interior: the caller projects on the plane
}

// Closest point of mesh triangle t to x. A face point is the projection on the triangle's plane,
// as for an analytic plane; `plane_side` gets the signed distance (x - p).n (faces only) and
// `distance` the unsigned one.
Closest closest_on_mesh_triangle(const MeshGeometry& g, std::uint32_t t, const Vec3& x,
                                 double& plane_side) {
  const auto& v = g.mesh.vertices;
  const auto& tri = g.mesh.triangles[t];
  Closest q = closest_on_triangle(x, v[tri[0]], v[tri[1]], v[tri[2]]);
  if (q.feature == Feature::kFace) {
    const Vec3& nf = g.normal[t];
    plane_side = (x - v[tri[0]]).dot(nf);
    q.point = x - plane_side * nf;
    q.distance = std::abs(plane_side);
  } else {
    q.distance = (q.point - x).norm();
  }
  return q;
}

}  // namespace

void mesh_candidates(const MeshGeometry& g, const Vec3& x, double reach,
                     std::vector<std::uint32_t>& out) {
  if ((x - g.centre).norm() > g.radius + reach) return;
  const std::size_t first = out.size();
  const Vec3 half = Vec3::Constant(reach);
  for_each_triangle_in_box(g.grid, x - half, x + half, [&](std::uint32_t t) {
    double side = 0;
    if (closest_on_mesh_triangle(g, t, x, side).distance <= reach) out.push_back(t);
  });
  std::sort(out.begin() + std::ptrdiff_t(first), out.end());  // in place: no allocation
}

MeshContactPoint mesh_closest_point(const MeshGeometry& g, const Vec3& x) {
  MeshContactPoint best{x, Vec3::UnitZ(), std::numeric_limits<double>::infinity()};
  for (std::uint32_t t = 0; t < g.mesh.triangles.size(); ++t) {
    double side = 0;
    const Closest q = closest_on_mesh_triangle(g, t, x, side);
    const double d = q.distance;
    if (d < best.distance) {
      best.point = q.point;
      best.distance = d;
      best.normal = d > 0 ? Vec3((q.point - x) / d) : Vec3(-g.normal[t]);
    }
  }
  return best;
}

double mesh_winding_number(const MeshGeometry& g, const Vec3& x) {
  const auto& v = g.mesh.vertices;
  double omega = 0;
  for (const auto& tri : g.mesh.triangles) {
    const Vec3 a = v[tri[0]] - x, b = v[tri[1]] - x, c = v[tri[2]] - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * kPi);
}

namespace {

// Rounding bounds of the signs below. A 2-D orientation (a - p) x (b - p) computed in doubles
// from the coordinates has the sign of the exact value when its magnitude exceeds
// (3 + 16 eps) eps (|l| + |r|), l and r the two products (Shewchuk 1997, Discrete Comput. Geom.
// 18:305, the error bound of the orient2d filter): 1e-15 keeps a threefold margin. The crossing's
// height (below) sums three such values times a coordinate difference; its error stays below
// ~8e-16 of the sum of the magnitudes, and 1e-14 keeps a tenfold margin.
constexpr double kOrientBound = 1e-15;
constexpr double kHeightBound = 1e-14;

// The winding number of a closed mesh about x from the ray x + s e_axis, s of sign `dir` (+1 or
// -1), through the triangles listed in the ray's column of grid cells: the sum over the
// triangles the ray crosses of sign(n . ray) (+1 leaving an outward mesh, -1 entering). Returns
// false if a sign was too close to call.
//
// With (u, w, axis) right-handed and the vertices a, b, c taken relative to x, the ray crosses
// triangle abc when x's projection lies inside the projected triangle: the three orientations
// e_ab = a_u b_w - a_w b_u, e_bc, e_ca share one sign sigma, which is sign(n_axis). The
// crossing's coordinate along the axis is (e_bc a_axis + e_ca b_axis + e_ab c_axis) /
// (e_ab + e_bc + e_ca) (barycentric weights from the sub-triangles' areas), on the ray when its
// sign is dir; the crossing then counts sign(n . ray) = sigma dir. A projection on an edge or
// vertex (an orientation of 0) is never decided here: it is "too close to call" like any
// orientation within rounding, so no crossing is counted twice or missed.
bool ray_winding(const MeshGeometry& g, const Vec3& x, int axis, int dir, int& winding) {
  const MeshGrid& grid = g.grid;
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  winding = 0;
  if (x[u] < grid.lo[u] || x[u] > grid.lo[u] + grid.cell * grid.dims[u] || x[w] < grid.lo[w] ||
      x[w] > grid.lo[w] + grid.cell * grid.dims[w])
    return true;  // the ray misses the grid, hence every triangle
  std::int32_t c[3];
  for (int d = 0; d < 3; ++d) c[d] = grid.cell_of(x[d], d);
  const std::int32_t start = c[axis], stop = dir > 0 ? grid.dims[axis] : -1;
  const auto& vert = g.mesh.vertices;
  for (std::int32_t k = start; k != stop; k += dir) {
    c[axis] = k;
    const std::size_t cell = grid.index(c[0], c[1], c[2]);
    for (std::uint32_t e = grid.cell_start[cell]; e < grid.cell_start[cell + 1]; ++e) {
      const std::uint32_t t = grid.cell_triangle[e];
      const auto& range = grid.triangle_cells[t];
      // once per triangle: in the first cell of its range the ray visits
      if ((dir > 0 ? std::max(range[axis], start) : std::min(range[3 + axis], start)) != k)
        continue;
      const auto& tri = g.mesh.triangles[t];
      const Vec3 p[3] = {vert[tri[0]] - x, vert[tri[1]] - x, vert[tri[2]] - x};
      double orient[3], magnitude[3];
      int pos = 0, neg = 0;
      for (int q = 0; q < 3; ++q) {  // orientation of the edge opposite vertex q
        const Vec3& a = p[(q + 1) % 3];
        const Vec3& b = p[(q + 2) % 3];
        const double l = a[u] * b[w], r = a[w] * b[u];
        orient[q] = l - r;
        magnitude[q] = std::abs(l) + std::abs(r);
        if (orient[q] > kOrientBound * magnitude[q]) ++pos;
        if (orient[q] < -kOrientBound * magnitude[q]) ++neg;
      }
      if (pos > 0 && neg > 0) continue;  // certainly outside the projected triangle
      if (pos + neg < 3) return false;   // on, or within rounding of, an edge's plane
      const double height =
          orient[0] * p[0][axis] + orient[1] * p[1][axis] + orient[2] * p[2][axis];
      const double bound = kHeightBound * (magnitude[0] * std::abs(p[0][axis]) +
                                           magnitude[1] * std::abs(p[1][axis]) +
                                           magnitude[2] * std::abs(p[2][axis]));
      if (std::abs(height) <= bound) return false;  // x on, or within rounding of, the face
      const int sigma = pos == 3 ? 1 : -1;
      if ((height > 0 ? 1 : -1) * sigma == dir) winding += sigma * dir;
    }
  }
  return true;
}

}  // namespace

bool mesh_contains(const MeshGeometry& g, const Vec3& x) {
  if (!g.closed || !((x - g.centre).norm() <= g.radius)) return false;
  // the axes in turn (z first: grains mostly lie in horizontal layers), each towards the nearer
  // end of the grid
  for (const int axis : {2, 0, 1}) {
    const MeshGrid& grid = g.grid;
    const int dir = 2 * grid.cell_of(x[axis], axis) < grid.dims[axis] ? -1 : 1;
    int winding = 0;
    if (ray_winding(g, x, axis, dir, winding)) return winding > 0;
  }
  return mesh_winding_number(g, x) > 0.5;
}

int mesh_contacts(const MeshGeometry& g, const Vec3& x, double r, const std::uint32_t* cand,
                  std::size_t n, MeshContactPoint* out) {
  constexpr std::size_t kStack = 64;
  Closest stack[kStack];
  Closest* res = stack;
  if (n > kStack) {
    // a grain with many candidates (a fine mesh): a buffer per thread, grown once, so the step
    // allocates nothing once it has seen its largest candidate count
    thread_local std::vector<Closest> scratch;
    if (scratch.size() < n) scratch.resize(n);
    res = scratch.data();
  }
  double crossed_s = std::numeric_limits<double>::infinity();  // nearest face seen from behind
  std::size_t crossed = n;
  for (std::size_t c = 0; c < n; ++c) {
    double s = 0;
    Closest q = closest_on_mesh_triangle(g, cand[c], x, s);
    // a one-sided mesh is touched from the grains' side only; from behind, a face result only
    // serves as a crossing (below)
    if (q.feature == Feature::kFace && g.grain_side * s < 0) {
      q.distance = std::numeric_limits<double>::infinity();
      if (std::abs(s) < std::abs(crossed_s)) {
        crossed_s = s;
        crossed = c;
      }
    }
    res[c] = q;
  }
  // Result of the candidate triangle t, or null when t is not a candidate (it was beyond the
  // list's reach at the last rebuild, so it holds no point near the grain now).
  auto result_of = [&](std::uint32_t t) -> const Closest* {
    const std::uint32_t* it = std::lower_bound(cand, cand + n, t);
    return (it != cand + n && *it == t) ? &res[it - cand] : nullptr;
  };
  // m: points closer than this are one point; at least some rounding errors of the coordinates
  const double tol = std::max(1e-9 * r, 1e-13 * (x.norm() + g.radius));
  auto same_point = [&](const Closest* q, const Vec3& p) {
    return !q || (q->point - p).squaredNorm() <= tol * tol;
  };
  int count = 0;
  Feature kept_feature[kMaxMeshContacts];
  for (std::size_t c = 0; c < n; ++c) {
    const Closest& q = res[c];
    if (!(q.distance < r)) continue;
    const std::uint32_t t = cand[c];
    // A point on an edge or vertex is a contact only if every other triangle containing it has
    // it as its own closest point. The closest point of a triangle is unique (the squared
    // distance is strictly convex), so otherwise that triangle comes strictly closer and the
    // point is no local minimum of the distance to the surface: behind a convex edge the
    // neighbour's face takes the contact; at a concave edge both faces do (two contacts).
    if (q.feature == Feature::kEdge) {
      const std::int32_t u = g.neighbour[t][q.index];
      if (u >= 0 && !same_point(result_of(std::uint32_t(u)), q.point)) continue;
    } else if (q.feature == Feature::kVertex) {
      const std::uint32_t vi = g.mesh.triangles[t][q.index];
      bool minimum = true;
      for (std::uint32_t k = g.vertex_start[vi]; minimum && k < g.vertex_start[vi + 1]; ++k)
        minimum = same_point(result_of(g.vertex_triangles[k]), q.point);
      if (!minimum) continue;
    }
    // Triangles meeting at an edge or vertex report the same point: keep it once, as the face
    // contact if one triangle saw it as a face (its normal is the exact plane normal).
    int same = -1;
    for (int k = 0; k < count; ++k)
      if ((out[k].point - q.point).squaredNorm() <= tol * tol) same = k;
    MeshContactPoint m{q.point, Vec3::Zero(), q.distance};
    if (q.feature == Feature::kFace || q.distance == 0) {  // (centre on an edge: its face's)
      const Vec3& nf = g.normal[t];
      const bool front = g.grain_side != 0 ? g.grain_side > 0 : (x - q.point).dot(nf) >= 0;
      m.normal = front ? Vec3(-nf) : nf;
    } else {
      m.normal = (q.point - x) / q.distance;
    }
    if (same >= 0) {
      if (q.feature < kept_feature[same]) {
        out[same] = m;
        kept_feature[same] = q.feature;
      }
      continue;
    }
    if (count < kMaxMeshContacts) {
      out[count] = m;
      kept_feature[count++] = q.feature;
    } else {  // more distinct contacts than slots (a grain in a cusp): keep the deepest
      int worst = 0;
      for (int k = 1; k < count; ++k)
        if (out[k].distance > out[worst].distance) worst = k;
      if (m.distance < out[worst].distance) {
        out[worst] = m;
        kept_feature[worst] = q.feature;
      }
    }
  }
  // A grain whose centre crossed a face of a one-sided mesh, and touches nothing from the
  // grains' side: as for a one-sided analytic wall, a negative distance pushes it back, and its
  // overlap (beyond the radius) is seen by the instability check. (A grain over one face of a
  // sharp edge may lie behind the other's plane: it has a contact from the front, so no crossing.)
  if (count == 0 && crossed < n && std::abs(crossed_s) < r) {
    const Vec3& nf = g.normal[cand[crossed]];
    out[count++] = {x - crossed_s * nf, g.grain_side > 0 ? Vec3(-nf) : nf, -std::abs(crossed_s)};
  }
  return count;
}

}  // namespace regolith
