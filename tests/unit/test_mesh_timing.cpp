// Measurements, not checks (disabled; run with --gtest_also_run_disabled_tests
// --gtest_filter='*MeshTiming*'): the start-up check of 1e5 grains inside a closed mesh container
// of ~1e4 triangles (every grain lies inside the mesh's bounding sphere, so every grain needs the
// inside test), and one rebuild of that container's candidate lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "../support/mesh_builders.hpp"
#include "sim/setup.hpp"
#include "walls/mesh_contact.hpp"
#include "walls/wall_contacts.hpp"

namespace regolith {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(DISABLED_MeshTiming, InsideCheckOf1e5GrainsInA1e4TriangleContainer) {
  Wall w;
  w.name = "container";
  w.shape = WallShape::kMesh;
  w.mesh = build_mesh_geometry(testing::geodesic_sphere(0.5, 23), -1);  // 10,580 triangles
  ASSERT_TRUE(w.mesh->closed);
  // 1e5 grains of radius 5 mm on a jittered cubic lattice (spacing 17 mm) within 0.4945 m of the
  // centre, the outermost ones: those near the surface come within the skin of it (the faces lie
  // 0.4998 m or more from the centre), none overlaps it
  Particles p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  const double h = 0.017, r = 5e-3;
  std::vector<Vec3> sites;
  for (int i = -30; i <= 30; ++i)
    for (int j = -30; j <= 30; ++j)
      for (int k = -30; k <= 30; ++k) {
        const Vec3 x = h * Vec3(i, j, k) + Vec3(jitter(rng), jitter(rng), jitter(rng));
        if (x.norm() < 0.4945) sites.push_back(x);
      }
  ASSERT_GE(sites.size(), 100000u);
  std::sort(sites.begin(), sites.end(),
            [](const Vec3& a, const Vec3& b) { return a.norm() > b.norm(); });
  for (std::size_t i = 0; i < 100000; ++i)
    p.add(std::int64_t(i), sites[i], Vec3::Zero(), Vec3::Zero(), r, 2500, 0);
  Scenario s;
  s.path = "timing";
  auto t0 = std::chrono::steady_clock::now();
  check_initial_overlaps(s.path.string(), s.max_initial_overlap, p, {w}, 0);
  const double check = seconds_since(t0);
  std::vector<MeshContactList> lists;
  t0 = std::chrono::steady_clock::now();
  rebuild_mesh_lists(p, {w}, 1e-3, lists, 1);
  const double first = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  rebuild_mesh_lists(p, {w}, 1e-3, lists, 1);
  const double second = seconds_since(t0);
  std::printf(
      "%zu grains, %zu triangles: initial-overlap check %.3f s; mesh list rebuild %.4f s "
      "(first), %.4f s (again); %zu grains listed, %zu candidates\n",
      p.size(), w.mesh->mesh.triangles.size(), check, first, second, lists[0].grain.size(),
      lists[0].cand.size());
}

}  // namespace
}  // namespace regolith
