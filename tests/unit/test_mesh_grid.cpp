// The mesh's cell grid against brute force: the candidate triangles of a grain are exactly the
// triangles within its reach, and the inside test is the winding number; the start-up check
// gives its messages through them; and the list rebuilds, the queries and a step with meshes
// allocate nothing once their arrays have grown (a counting operator new, below).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <string>

#include "../support/harness.hpp"
#include "../support/mesh_builders.hpp"
#include "core/error.hpp"
#include "sim/setup.hpp"
#include "walls/mesh_contact.hpp"
#include "walls/wall_contacts.hpp"

// Every operator new of the test program counted, so a test can check that a stretch of code
// allocates nothing (sanitizer builds keep their own allocator and skip those tests).
#if !defined(REGOLITH_SANITIZE_BUILD)
namespace {
std::atomic<long> g_allocations{0};
void* counted_alloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace
void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#define REGOLITH_COUNTS_ALLOCATIONS 1
#else
#define REGOLITH_COUNTS_ALLOCATIONS 0
#endif

namespace regolith {
namespace {

long allocations() {
#if REGOLITH_COUNTS_ALLOCATIONS
  return g_allocations.load();
#else
  return 0;
#endif
}

std::filesystem::path geometry(const char* name) {
  return std::filesystem::path(REGOLITH_SOURCE_DIR) / "geometry" / name;
}

// Distance from x to triangle abc, computed apart from the library's region tests: the plane
// distance if x projects inside the triangle, else the nearest of the three edges.
double brute_distance(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const Vec3 q = x - n * (n.dot(x - a) / n.squaredNorm());
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return (x - q).norm();
  auto segment = [&](const Vec3& p0, const Vec3& p1) {
    const double s = std::clamp((x - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(), 0.0, 1.0);
    return (x - (p0 + s * (p1 - p0))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

struct Case {
  std::string name;
  std::shared_ptr<const MeshGeometry> g;
};

std::vector<Case> meshes() {
  std::vector<Case> c;
  c.push_back({"geodesic sphere k=12", build_mesh_geometry(testing::geodesic_sphere(1.0, 12))});
  c.push_back(
      {"icosphere_r1_s3.stl", build_mesh_geometry(load_mesh(geometry("icosphere_r1_s3.stl")))});
  c.push_back({"cylinder_r0.5_h1_n64.stl",
               build_mesh_geometry(load_mesh(geometry("cylinder_r0.5_h1_n64.stl")))});
  c.push_back({"unit_cube.obj", build_mesh_geometry(load_mesh(geometry("unit_cube.obj")))});
  c.push_back({"grid cube n=7", build_mesh_geometry(testing::grid_cube(1.0, 7))});
  c.push_back({"plate_irregular.obj (open)",
               build_mesh_geometry(load_mesh(geometry("plate_irregular.obj")))});
  return c;
}

Vec3 box_lo(const MeshGeometry& g) {
  return g.grid.lo;
}
Vec3 box_hi(const MeshGeometry& g) {
  Vec3 hi = Vec3::Constant(-1e300);
  for (const Vec3& v : g.mesh.vertices) hi = hi.cwiseMax(v);
  return hi;
}

TEST(MeshGrid, CandidatesAreExactlyTheTrianglesWithinReach) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  for (const Case& c : meshes()) {
    const MeshGeometry& g = *c.g;
    const Vec3 lo = box_lo(g), hi = box_hi(g);
    const double size = (hi - lo).norm();
    std::vector<std::uint32_t> cand, brute;
    std::size_t listed = 0, total = 0;
    for (int n = 0; n < 3000; ++n) {
      // radius + skin from 0.2% to 15% of the box's diagonal; every other grain in and around
      // the box, the others near a random point of the surface (within 1.5 reach of it)
      const double reach = size * (0.002 + 0.148 * u(rng) * u(rng));
      Vec3 x;
      if (n % 2 == 0) {
        for (int d = 0; d < 3; ++d)
          x[d] = lo[d] - 0.2 * size + (hi[d] - lo[d] + 0.4 * size) * u(rng);
      } else {
        const auto& tri = g.mesh.triangles[std::size_t(u(rng) * g.mesh.triangles.size())];
        double a = u(rng), b = u(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        const Vec3 dir = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
        x = g.mesh.vertices[tri[0]] + a * (g.mesh.vertices[tri[1]] - g.mesh.vertices[tri[0]]) +
            b * (g.mesh.vertices[tri[2]] - g.mesh.vertices[tri[0]]) + 1.5 * reach * u(rng) * dir;
      }
      cand.clear();
      mesh_candidates(g, x, reach, cand);
      brute.clear();
      for (std::uint32_t t = 0; t < g.mesh.triangles.size(); ++t) {
        const auto& tri = g.mesh.triangles[t];
        if (brute_distance(x, g.mesh.vertices[tri[0]], g.mesh.vertices[tri[1]],
                           g.mesh.vertices[tri[2]]) <= reach)
          brute.push_back(t);
      }
      ASSERT_EQ(cand, brute) << c.name << ": grain at " << x.transpose() << ", reach " << reach;
      listed += !cand.empty();
      total += cand.size();
    }
    std::printf(
        "%-28s %6zu triangles, grid %d x %d x %d: %zu of 3000 grains with candidates, "
        "%.1f each\n",
        c.name.c_str(), g.mesh.triangles.size(), g.grid.dims[0], g.grid.dims[1], g.grid.dims[2],
        listed, double(total) / std::max<std::size_t>(listed, 1));
    EXPECT_GT(listed, 1000u) << c.name;  // the comparison is not vacuous
  }
}

TEST(MeshGrid, InsideTestIsTheWindingNumber) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  // a solid sphere with a spherical cavity (the inner sphere wound inward): inside is the shell
  TriangleMesh hollow = testing::geodesic_sphere(1.0, 9, Vec3(0.1, 0, 0));
  {
    TriangleMesh inner = testing::geodesic_sphere(0.5, 6, Vec3(0.2, 0.1, 0));
    const std::uint32_t off = std::uint32_t(hollow.vertices.size());
    hollow.vertices.insert(hollow.vertices.end(), inner.vertices.begin(), inner.vertices.end());
    for (const auto& t : inner.triangles)
      hollow.triangles.push_back({t[0] + off, t[2] + off, t[1] + off});
  }
  std::vector<Case> cases = meshes();
  cases.pop_back();  // the open plate: nothing is inside it
  cases.push_back({"sphere with a cavity", build_mesh_geometry(std::move(hollow))});
  for (const Case& c : cases) {
    const MeshGeometry& g = *c.g;
    ASSERT_TRUE(g.closed) << c.name;
    const Vec3 lo = box_lo(g), hi = box_hi(g);
    const double size = (hi - lo).norm();
    // coordinates drawn at random, and drawn from the vertices' own coordinates: a point in line
    // with edges along all three axes (a structured mesh) exercises the fall-backs
    std::vector<double> coords[3];
    for (const Vec3& v : g.mesh.vertices)
      for (int d = 0; d < 3; ++d) coords[d].push_back(v[d]);
    int inside = 0, outside = 0;
    for (int n = 0; n < 6000; ++n) {
      Vec3 x;
      for (int d = 0; d < 3; ++d) {
        const bool aligned = n % 3 != 0 && u(rng) < 0.7;
        x[d] = aligned ? coords[d][std::size_t(u(rng) * coords[d].size())]
                       : lo[d] - 0.1 * size + (hi[d] - lo[d] + 0.2 * size) * u(rng);
      }
      // the winding number is ill-conditioned on the surface itself
      if (mesh_closest_point(g, x).distance < 1e-9 * size) continue;
      const bool reference = mesh_winding_number(g, x) > 0.5;
      ASSERT_EQ(mesh_contains(g, x), reference) << c.name << ": point " << x.transpose();
      (reference ? inside : outside)++;
    }
    std::printf("%-28s %d points inside, %d outside\n", c.name.c_str(), inside, outside);
    EXPECT_GT(inside, 300) << c.name;
    EXPECT_GT(outside, 300) << c.name;
  }
}

// The start-up check's three mesh messages, from the file and key of the scenario.
TEST(MeshGrid, StartUpCheckNamesGrainsInsideOutsideOrThroughAClosedMesh) {
  Scenario s;
  s.path = "meshes.toml";
  Wall solid;
  solid.name = "box";
  solid.shape = WallShape::kMesh;
  solid.mesh = build_mesh_geometry(testing::grid_cube(0.04, 6));  // side = "outer"
  Wall container = solid;
  container.name = "tank";
  container.mesh = build_mesh_geometry(testing::geodesic_sphere(0.05, 20), -1);
  auto message = [&](const Wall& w, const Vec3& x) -> std::string {
    Particles p;  // a grain where it belongs (away from the box, inside the tank), and grain 7
    const Vec3 fine = &w == &solid ? Vec3(0.3, 0, 0) : Vec3(-0.02, -0.02, 0.01);
    p.add(0, fine, Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 0);
    p.add(7, x, Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 0);
    try {
      check_initial_overlaps(s.path.string(), s.max_initial_overlap, p, {w}, 0);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  auto has = [](const std::string& m, const char* part) {
    return m.find(part) != std::string::npos;
  };
  // a grain deep inside the solid box, one outside the tank, one through a face of each
  std::string m = message(solid, Vec3(0.003, -0.002, 0.001));
  EXPECT_TRUE(has(m, "meshes.toml") && has(m, "'grains'") &&
              has(m,
                  "grain 7 lies inside the closed mesh of wall 'box' at the start (side = "
                  "\"outer\"); move the mesh or the grains"))
      << m;
  m = message(container, Vec3(0.0, 0.0, 0.06));
  EXPECT_TRUE(has(m,
                  "grain 7 lies outside the closed mesh of wall 'tank' at the start (side = "
                  "\"inner\")"))
      << m;
  m = message(solid, Vec3(0.0, 0.0, 0.0205));
  EXPECT_TRUE(has(m, "grain 7 overlaps wall 'box' by 0.0005 m at the start")) << m;
  m = message(container, Vec3(0.0, 0.0499, 0.0));
  EXPECT_TRUE(has(m, "grain 7 overlaps wall 'tank' by")) << m;
  // grains just clear of the surfaces, and grains in line with the box's grid lines (where the
  // inside test falls back to other axes): accepted
  EXPECT_EQ(message(solid, Vec3(0.0, 0.0, 0.0211)), "");
  EXPECT_EQ(message(solid, Vec3(0.02 / 3, 0.02 / 3, 0.03)), "");
  EXPECT_EQ(message(container, Vec3(0.001, 0.002, -0.003)), "");
  EXPECT_EQ(message(container, Vec3(0.0, 0.0, 0.0)), "");
}

TEST(MeshGrid, RebuildsAndQueriesAllocateNothingOnceGrown) {
  if (!REGOLITH_COUNTS_ALLOCATIONS) GTEST_SKIP() << "sanitizer build: allocations not counted";
  Wall w;
  w.name = "ball";
  w.shape = WallShape::kMesh;
  w.mesh = build_mesh_geometry(testing::geodesic_sphere(0.05, 16));
  // grains around the ball, some within the skin of it
  Particles p;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> gauss(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 dir = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    p.add(i, dir * (0.0515 + 0.003 * std::abs(gauss(rng))), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500,
          0);
  }
  {  // the counter counts
    const long before = allocations();
    std::vector<int> probe(10);
    probe[3] = 1;
    EXPECT_GT(allocations() - before, 0);
  }
  const std::vector<Wall> walls = {w};
  for (int threads : {1, 2}) {
    std::vector<MeshContactList> lists;
    rebuild_mesh_lists(p, walls, 1e-3, lists, threads);
    rebuild_mesh_lists(p, walls, 1e-3, lists, threads);  // both buffers have grown
    ASSERT_GT(lists[0].grain.size(), 100u);
    const std::vector<std::uint32_t> cand = lists[0].cand;
    const long before = allocations();
    for (int k = 0; k < 5; ++k) rebuild_mesh_lists(p, walls, 1e-3, lists, threads);
    EXPECT_EQ(allocations() - before, 0) << threads << " threads";
    EXPECT_EQ(lists[0].cand, cand);
  }
  std::vector<std::uint32_t> out;
  out.reserve(w.mesh->mesh.triangles.size());
  const long before = allocations();
  bool any_inside = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.clear();
    mesh_candidates(*w.mesh, p.position[i], 5e-3, out);
    any_inside |= mesh_contains(*w.mesh, 0.5 * p.position[i]);
  }
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_TRUE(any_inside);
}

// A step with a mesh among grains allocates nothing: grains resting on a meshed box, and a
// second meshed box moving past above them, so that the mesh lists are rebuilt every few steps
// while the grains (at rest) keep their neighbour list.
TEST(MeshGrid, StepsWithMeshesAllocateNothing) {
  if (!REGOLITH_COUNTS_ALLOCATIONS) GTEST_SKIP() << "sanitizer build: allocations not counted";
  Wall floor;
  floor.name = "floor";
  floor.shape = WallShape::kMesh;
  floor.mesh = build_mesh_geometry(testing::grid_cube(0.04, 8));
  floor.origin0 = Vec3(0, 0, -0.02);  // top face at z = 0
  Wall mover = floor;
  mover.name = "mover";
  mover.mesh = build_mesh_geometry(testing::grid_cube(0.01, 3));
  mover.origin0 = Vec3(-0.03, 0, 0.01);
  mover.motion.kind = MotionKind::kConstantVelocity;
  mover.motion.velocity = Vec3(2.0, 0, 0);  // m/s: 2 mm in 500 steps, twice the skin
  const double r = 1e-3, k = 1e3, rho = 2500, g = 9.81;
  const double m = rho * 4.0 / 3.0 * kPi * r * r * r;
  Particles p;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)  // at their static overlap m g / k, 3 mm apart
      p.add(5 * i + j, Vec3(3e-3 * (i - 2), 3e-3 * (j - 2), r - m * g / k), Vec3::Zero(),
            Vec3::Zero(), r, rho, 0);
  Simulation sim(p, {floor, mover}, {testing::material(0.5, 0.5, 0.4)}, testing::contact(k), {},
                 testing::settings(2e-6, Vec3(0, 0, -g)));
  sim.initialize();
  const long start = allocations();
  for (int s = 0; s < 1000; ++s) sim.step();
  EXPECT_GT(allocations() - start, 0);  // the first rebuilds grow the spare buffers
  const long before = allocations();
  for (int s = 0; s < 1000; ++s) sim.step();
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_EQ(sim.diagnostics().wall_contacts, 25);  // the grains still rest on the floor
  double v_max = 0;
  for (const Vec3& v : sim.grains.velocity) v_max = std::max(v_max, v.norm());
  EXPECT_LT(v_max, 1e-6);
}

}  // namespace
}  // namespace regolith
