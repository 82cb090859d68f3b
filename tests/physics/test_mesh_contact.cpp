// Grain-mesh contact against the analytic surfaces it tessellates. A tessellated surface must
// give the force history of the exact surface: one contact on a face, an edge or a vertex, never
// one per triangle, and the same whether the mesh is coarse or refined.
//  - a grain resting on, and sliding and rolling across, an irregularly tessellated plate
//    (skinny triangles, vertices where 6-13 triangles meet) = the analytic plane, to 1e-9;
//  - a grain dropped onto an edge of a meshed box = the same grain on the analytic edge (a
//    segment: the closest point of an edge is on its line), onto a corner = on a point, for the
//    12-triangle box and the box refined 10x (1200 triangles);
//  - a grain in a concave corner of a mesh = the grain between the two analytic planes (two
//    contacts, one per face).
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/harness.hpp"
#include "../support/mesh_builders.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {
namespace {

using testing::contact;
using testing::grid_cube;
using testing::material;
using testing::settings;

std::filesystem::path geometry(const char* name) {
  return std::filesystem::path(REGOLITH_SOURCE_DIR) / "geometry" / name;
}

Wall mesh_wall(TriangleMesh m, const char* name = "mesh") {
  Wall w;
  w.name = name;
  w.shape = WallShape::kMesh;
  w.mesh = build_mesh_geometry(std::move(m));
  return w;
}

struct Trace {
  std::vector<Vec3> force, torque, position, velocity;
  int max_contacts = 0;
  int contact_steps = 0;
};

Trace run(Particles p, std::vector<Wall> walls, const Material& mat, RollingModel rolling,
          double dt, Vec3 gravity, int steps) {
  Simulation sim(p, std::move(walls), {mat}, contact(1e4, TangentialModel::kLinearHistory, rolling),
                 {}, settings(dt, gravity, 5e-4));
  sim.initialize();
  Trace t;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    t.force.push_back(sim.grains.force[0]);
    t.torque.push_back(sim.grains.torque[0]);
    t.position.push_back(sim.grains.position[0]);
    t.velocity.push_back(sim.grains.velocity[0]);
    t.max_contacts = std::max<int>(t.max_contacts, int(sim.diagnostics().wall_contacts));
    if (sim.diagnostics().wall_contacts > 0) ++t.contact_steps;
  }
  return t;
}

// Largest difference between two traces relative to the largest force (torque) seen.
double relative_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double scale = 0, diff = 0;
  for (std::size_t s = 0; s < a.size(); ++s) {
    scale = std::max(scale, a[s].norm());
    diff = std::max(diff, (a[s] - b[s]).norm());
  }
  return scale > 0 ? diff / scale : diff;
}

TEST(MeshContact, ShakenTessellatedPlateMatchesShakenPlane) {
  // a mesh wall with a prescribed motion: the plate oscillates vertically (A = 0.05 mm, 60 Hz:
  // peak acceleration 0.72 g) under a grain resting and rolling on it
  Wall mesh = mesh_wall(load_mesh(geometry("plate_irregular.obj"), 0.1));
  Wall plane = testing::floor_plane();
  for (Wall* w : {&mesh, &plane}) {
    w->motion.kind = MotionKind::kOscillation;
    w->motion.amplitude = 5e-5;
    w->motion.angular_frequency = 2 * kPi * 60;
  }
  const double r = 2e-3;
  Particles p;
  p.add(0, Vec3(-0.013, -0.009, r), Vec3(0.1, 0.05, 0), Vec3::Zero(), r, 2500, 0);
  const Material mat = material(0.5, 0.5, 0.4, 0.1);
  const Trace a = run(p, {plane}, mat, RollingModel::kSds, 2e-6, Vec3(0, 0, -9.81), 50000);
  const Trace m = run(p, {mesh}, mat, RollingModel::kSds, 2e-6, Vec3(0, 0, -9.81), 50000);
  const double df = relative_difference(a.force, m.force);
  std::printf("shaken plate: %d contact steps, max contacts %d; rel. diff force %.2e\n",
              m.contact_steps, m.max_contacts, df);
  EXPECT_GT(m.contact_steps, 40000);
  EXPECT_EQ(m.max_contacts, 1);
  EXPECT_LT(df, 1e-9);
}

TEST(MeshContact, TessellatedPlateMatchesAnalyticPlane) {
  // 0.1 m plate scaled from geometry/plate_irregular.obj; its hub vertex (valence 10) is at
  // (-0.013, -0.009). A 2 mm grain falls onto it, settles, then slides and rolls across the hub
  // and the skinny strips with friction and sds rolling resistance.
  const TriangleMesh plate = load_mesh(geometry("plate_irregular.obj"), 0.1);
  const Wall mesh = mesh_wall(plate);
  Wall plane = testing::floor_plane();
  const Material mat = material(0.5, 0.5, 0.4, 0.1);
  const double r = 2e-3, dt = 2e-6;
  for (const Vec3& v0 : {Vec3(0, 0, -0.05), Vec3(0.6, 0.05, -0.02), Vec3(0.2, -0.45, -0.01)}) {
    Particles p;
    p.add(0, Vec3(-0.013 - 4e-2 * v0.x(), -0.009 - 4e-2 * v0.y(), r + 2e-5), v0, Vec3(0, 30, 0), r,
          2500, 0);
    const Vec3 g(0, 0, -9.81);
    const int steps = 50000;  // 0.1 s
    const Trace a = run(p, {plane}, mat, RollingModel::kSds, dt, g, steps);
    const Trace m = run(p, {mesh}, mat, RollingModel::kSds, dt, g, steps);
    const double df = relative_difference(a.force, m.force);
    const double dtq = relative_difference(a.torque, m.torque);
    std::printf(
        "plate, v0 = (%g, %g, %g): %d contact steps, max contacts %d; rel. diff force "
        "%.2e, torque %.2e; path %.1f mm\n",
        v0.x(), v0.y(), v0.z(), m.contact_steps, m.max_contacts, df, dtq,
        1e3 * (m.position.back() - p.position[0]).norm());
    EXPECT_EQ(m.max_contacts, 1);
    EXPECT_GT(m.contact_steps, steps / 2);
    EXPECT_LT(df, 1e-9);
    EXPECT_LT(dtq, 1e-9);
  }
}

// A grain that comes down onto a feature of the box along `dir` (unit, towards the box) and
// slides along `along` while touching, with friction; the analytic reference is `exact`.
void check_feature(const Vec3& feature_point, const Vec3& dir, const Vec3& along, const Wall& exact,
                   const char* what) {
  const double r = 2e-3, dt = 2e-6;
  const Material mat = material(0.5, 0.5, 0.3);
  Particles p;
  p.add(0, feature_point - (r + 1e-4) * dir, 0.3 * dir + along, Vec3::Zero(), r, 2500, 0);
  const int steps = 3000;
  const Trace a = run(p, {exact}, mat, RollingModel::kNone, dt, Vec3::Zero(), steps);
  for (int n : {1, 10}) {
    const Trace m =
        run(p, {mesh_wall(grid_cube(0.02, n))}, mat, RollingModel::kNone, dt, Vec3::Zero(), steps);
    const double df = relative_difference(a.force, m.force);
    const double dv = relative_difference(a.velocity, m.velocity);
    const Vec3 v_out = m.velocity.back();
    std::printf(
        "%s, %d x %d grid per face (%d triangles): %d contact steps, max contacts %d; "
        "restitution along the normal %.6f; rel. diff force %.2e, velocity %.2e\n",
        what, n, n, 12 * n * n, m.contact_steps, m.max_contacts, -v_out.dot(dir) / 0.3, df, dv);
    EXPECT_EQ(m.max_contacts, 1) << what;
    EXPECT_GT(m.contact_steps, 100) << what;
    EXPECT_LT(df, 1e-9) << what;
    EXPECT_LT(dv, 1e-9) << what;
  }
}

TEST(MeshContact, BoxEdgeAndCornerMatchAnalyticEdgeAndPoint) {
  const double h = 0.01;  // half side of the 2 cm box
  // the edge x = z = h as a segment wall: axisymmetric profile of zero radius along e3 = y
  Wall edge;
  edge.name = "edge";
  edge.shape = WallShape::kAxisymmetric;
  edge.origin0 = Vec3(h, -h, h);
  edge.frame0 << 0, 1, 0,  // columns e1 = z, e2 = x, e3 = y
      0, 0, 1,             //
      1, 0, 0;
  edge.rho0 = edge.rho1 = 0;
  edge.z0 = 0;
  edge.z1 = 2 * h;
  const Vec3 bisector = Vec3(-1, 0, -1).normalized();
  check_feature(Vec3(h, 0.002, h), bisector, Vec3(0, 0.05, 0), edge, "edge, head-on");
  check_feature(Vec3(h, -0.003, h), Vec3(-1, 0, -0.6).normalized(), Vec3(0, 0.02, 0.01), edge,
                "edge, oblique");
  Wall corner;
  corner.name = "corner";
  corner.shape = WallShape::kSphereShell;
  corner.shell_radius = 0;
  corner.origin0 = Vec3(h, h, h);
  check_feature(Vec3(h, h, h), Vec3(-1, -1, -1).normalized(), Vec3(0.02, -0.02, 0), corner,
                "corner");
}

TEST(MeshContact, ConcaveCornerGivesOneContactPerFace) {
  // an L-shaped open mesh: floor z = 0 for x > 0, wall x = 0 for z > 0 (a concave edge along y)
  TriangleMesh m;
  m.source = "L";
  const double a = 0.02;
  m.vertices = {{0, -a, 0}, {a, -a, 0}, {a, a, 0}, {0, a, 0}, {0, -a, a}, {0, a, a}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const Wall mesh = mesh_wall(m);
  EXPECT_EQ(mesh.mesh->edge_class[0][2], EdgeClass::kFlat);  // the floor's diagonal
  Wall floor = testing::floor_plane();
  Wall side;
  side.name = "side";
  side.shape = WallShape::kPlane;
  side.frame0 << 0, 0, 1,  // columns e1 = y, e2 = z, e3 = x
      1, 0, 0,             //
      0, 1, 0;
  const double r = 2e-3;
  Particles p;
  p.add(0, Vec3(r + 1e-4, 0.001, r + 1e-4), Vec3(-0.2, 0.05, -0.3), Vec3::Zero(), r, 2500, 0);
  const Material mat = material(0.5, 0.5, 0.3);
  const Trace exact =
      run(p, {floor, side}, mat, RollingModel::kNone, 2e-6, Vec3(0, 0, -9.81), 20000);
  const Trace t = run(p, {mesh}, mat, RollingModel::kNone, 2e-6, Vec3(0, 0, -9.81), 20000);
  const double df = relative_difference(exact.force, t.force);
  std::printf("concave corner: max contacts %d (analytic %d); rel. diff force %.2e\n",
              t.max_contacts, exact.max_contacts, df);
  EXPECT_EQ(t.max_contacts, 2);
  EXPECT_LT(df, 1e-9);

  // the same edge from the open mesh's other side (x < 0, z < 0), where it is convex: one
  // contact, as on the analytic edge (a segment along y through the origin)
  Wall edge;
  edge.name = "edge";
  edge.shape = WallShape::kAxisymmetric;
  edge.origin0 = Vec3(0, -a, 0);
  edge.frame0 << 0, 1, 0,  // columns e1 = z, e2 = x, e3 = y
      0, 0, 1,             //
      1, 0, 0;
  edge.z1 = 2 * a;
  Particles q;
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  q.add(0, -(r + 1e-4) * dir + Vec3(0, 0.002, 0), 0.3 * dir + Vec3(0, 0.05, 0), Vec3::Zero(), r,
        2500, 0);
  const Trace e = run(q, {edge}, mat, RollingModel::kNone, 2e-6, Vec3::Zero(), 3000);
  const Trace u = run(q, {mesh}, mat, RollingModel::kNone, 2e-6, Vec3::Zero(), 3000);
  const double de = relative_difference(e.force, u.force);
  std::printf(
      "the concave edge seen from behind (convex): %d contact steps, max contacts %d; "
      "rel. diff force %.2e\n",
      u.contact_steps, u.max_contacts, de);
  EXPECT_GT(u.contact_steps, 100);
  EXPECT_EQ(u.max_contacts, 1);
  EXPECT_LT(de, 1e-9);
}

TEST(MeshContact, ClosedMeshAsContainerHoldsGrainsInside) {
  // a closed 4 cm box (4 x 4 grid per face) with grains inside (side = inner): a grain bouncing
  // on its floor, sliding off a vertex of the grid, = the analytic floor plane at z = -2 cm
  Wall box;
  box.name = "box";
  box.shape = WallShape::kMesh;
  box.mesh = build_mesh_geometry(grid_cube(0.04, 4), -1);
  Wall floor = testing::floor_plane(-0.02);
  const double r = 2e-3;
  Particles p;
  p.add(0, Vec3(-0.005, 0.0, -0.02 + r + 1e-3), Vec3(0.1, 0.0, -0.1), Vec3::Zero(), r, 2500, 0);
  const Material mat = material(0.5, 0.5, 0.4);
  const Trace a = run(p, {floor}, mat, RollingModel::kNone, 2e-6, Vec3(0, 0, -9.81), 60000);
  const Trace m = run(p, {box}, mat, RollingModel::kNone, 2e-6, Vec3(0, 0, -9.81), 60000);
  const double df = relative_difference(a.force, m.force);
  std::printf(
      "grain inside a closed box: %d contact steps, max contacts %d; rel. diff force "
      "%.2e\n",
      m.contact_steps, m.max_contacts, df);
  EXPECT_GT(m.contact_steps, 20000);  // it bounces, then rolls across the grid's lines
  EXPECT_EQ(m.max_contacts, 1);
  EXPECT_LT(df, 1e-9);
}

TEST(MeshContact, GrainThatCrossedAOneSidedFaceIsPushedBack) {
  // as a one-sided analytic plane does: a centre 0.2 r behind the top face of a solid box gives
  // one contact at distance -0.2 r with the outward push; seen from outside it is 0.2 r away
  const auto g = build_mesh_geometry(grid_cube(0.02, 3));
  const double r = 2e-3;
  for (const double dz : {-0.2 * r, 0.2 * r}) {
    const Vec3 x(0.001, -0.002, 0.01 + dz);
    std::vector<std::uint32_t> cand;
    mesh_candidates(*g, x, r, cand);
    MeshContactPoint mc[kMaxMeshContacts];
    const int n = mesh_contacts(*g, x, r, cand.data(), cand.size(), mc);
    ASSERT_EQ(n, 1) << "dz = " << dz;
    EXPECT_NEAR(mc[0].distance, dz, 1e-15);
    EXPECT_LT((mc[0].normal - Vec3(0, 0, -1)).norm(), 1e-15);  // from the grain to the surface
  }
}

TEST(MeshContact, EdgesAreClassified) {
  const auto g = build_mesh_geometry(grid_cube(1.0, 2));
  int flat = 0, convex = 0, other = 0;
  for (const auto& e : g->edge_class)
    for (EdgeClass c : e)
      (c == EdgeClass::kFlat ? flat : c == EdgeClass::kConvex ? convex : other)++;
  // 12 cube edges of 2 segments each, seen from both sides: 48 convex half-edges; the rest flat
  EXPECT_EQ(convex, 48);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(flat, 3 * 48 - 48);
  EXPECT_TRUE(g->closed);
}

}  // namespace
}  // namespace regolith
