// Wall groups (walls/wall_groups.hpp): which walls form one surface, where a primitive's closest
// point lies on its boundary, the contacts the local-minimum rule keeps at the features of a box,
// a T-junction and a closed cylinder, the scenario's `group` key, and the determinism of the group
// pass: bit-identical on 1-4 threads and across a restart from a checkpoint.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "../support/harness.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/scenario_reader.hpp"
#include "walls/wall_groups.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;

Wall rectangle(const std::string& name, const Vec3& centre, const Vec3& e3, const Vec3& e1,
               double a, double b, int group = 0) {
  Wall w;
  w.name = name;
  w.shape = WallShape::kRectangle;
  w.origin0 = centre;
  w.frame0.col(0) = e1;
  w.frame0.col(1) = e3.cross(e1);
  w.frame0.col(2) = e3;
  w.half_length_1 = a;
  w.half_length_2 = b;
  w.group = group;
  w.move_to(0.0);
  return w;
}

// The faces of the cube [-h, h]^3 (without the top z = +h if `open`), in group 0.
std::vector<Wall> box(double h, bool open = false, const Vec3& centre = Vec3::Zero()) {
  std::vector<Wall> walls;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (open && axis == 2 && side == 1) continue;
      Vec3 n = Vec3::Zero(), e1 = Vec3::Zero();
      n[axis] = side ? 1.0 : -1.0;
      e1[(axis + 1) % 3] = 1.0;
      walls.push_back(
          rectangle("face" + std::to_string(2 * axis + side), centre + h * n, n, e1, h, h));
    }
  return walls;
}

// The contacts of a grain at x of radius r with the first group of `walls`, every member a
// candidate: the walls they belong to and whether each is a face point.
struct Kept {
  std::vector<std::uint32_t> wall;
  std::vector<bool> face;
  std::vector<double> distance;
};

Kept contacts(const std::vector<Wall>& walls, const Vec3& x, double r) {
  const std::vector<WallGroup> groups = find_wall_groups(walls);
  EXPECT_EQ(groups.size(), 1u);
  const WallGroup& g = groups.front();
  std::vector<MemberPoint> pts;
  for (std::size_t m = 0; m < g.walls.size(); ++m) {
    const SurfacePoint sp = walls[g.walls[m]].closest(x);
    pts.push_back({sp, std::uint16_t(m), sp.distance < r});
  }
  int keep[kMaxGroupContacts];
  const int n = group_contacts(walls, g, x, r, pts.data(), pts.size(), keep);
  Kept k;
  for (int c = 0; c < n; ++c) {
    k.wall.push_back(g.walls[pts[keep[c]].member]);
    k.face.push_back(!pts[keep[c]].surface.boundary);
    k.distance.push_back(pts[keep[c]].surface.distance);
  }
  return k;
}

TEST(WallGroups, BodiesAndGroupIdsMakeSurfaces) {
  std::vector<Wall> w(8);
  for (Wall& x : w) x.shape = WallShape::kRectangle;
  w[0].shape = WallShape::kPlane;  // in no group
  w[1].group = w[2].group = 0;     // a static group
  w[3].body = w[4].body = 0;       // a body's primitives ...
  w[5].body = 0;
  w[5].shape = WallShape::kMesh;  // ... but not its mesh
  w[6].group = 1;                 // alone in its group: a surface of its own
  w[7].group = 0;
  const std::vector<WallGroup> g = find_wall_groups(w);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].walls, (std::vector<std::uint32_t>{1, 2, 7}));
  EXPECT_EQ(g[1].walls, (std::vector<std::uint32_t>{3, 4}));
  w[7].motion.kind = MotionKind::kConstantVelocity;
  EXPECT_THROW(find_wall_groups(w), std::invalid_argument);
}

TEST(WallGroups, ClosestPointsKnowWhereTheirPrimitiveEnds) {
  const Wall r = rectangle("r", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 1, 0.5);
  EXPECT_FALSE(r.closest(Vec3(0.3, 0.2, 1)).boundary);
  EXPECT_TRUE(r.closest(Vec3(1.3, 0.2, 1)).boundary);   // edge
  EXPECT_TRUE(r.closest(Vec3(1.3, -0.7, 1)).boundary);  // corner
  Wall d;
  d.shape = WallShape::kAxisymmetric;
  d.rho1 = 0.5;
  d.move_to(0);
  EXPECT_FALSE(d.closest(Vec3(0, 0, 1)).boundary);  // the centre of a disk
  EXPECT_FALSE(d.closest(Vec3(0.2, 0, 1)).boundary);
  EXPECT_TRUE(d.closest(Vec3(0.7, 0, 1)).boundary);  // its rim
  d.rho0 = 0.1;
  EXPECT_TRUE(d.closest(Vec3(0.05, 0, 1)).boundary);  // an annulus' inner rim
  Wall c;
  c.shape = WallShape::kAxisymmetric;
  c.rho0 = c.rho1 = 0.5;
  c.z1 = 1;
  c.side = WallSide::kInner;
  c.move_to(0);
  EXPECT_FALSE(c.closest(Vec3(0.2, 0, 0.5)).boundary);
  EXPECT_TRUE(c.closest(Vec3(0.2, 0, 1.2)).boundary);
  EXPECT_TRUE(c.closest(Vec3(0.7, 0, -0.2)).boundary);
  c.rho1 = 0;  // a pointed cone: its apex is no rim
  EXPECT_FALSE(c.closest(Vec3(0, 0, 1.5)).boundary);
}

TEST(WallGroups, OneContactPerFeatureOfABox) {
  const double h = 1, r = 0.2;
  const std::vector<Wall> b = box(h);
  // over the top face next to the edge x = z = h: the top face only (the side's edge point lies
  // on the top face, which is closer)
  Kept k = contacts(b, Vec3(h - 0.05, 0.3, h + 0.15), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 5u);
  EXPECT_TRUE(k.face[0]);
  // beyond the edge: one contact at the edge point both rectangles report
  k = contacts(b, Vec3(h + 0.1, 0.3, h + 0.1), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_FALSE(k.face[0]);
  EXPECT_NEAR(k.distance[0], 0.1 * std::sqrt(2.0), 1e-15);
  // beyond the corner: one, and over the top face next to the corner: the face alone
  EXPECT_EQ(contacts(b, Vec3(h + 0.1, h + 0.05, h + 0.1), r).wall.size(), 1u);
  k = contacts(b, Vec3(h - 0.05, h - 0.02, h + 0.15), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_TRUE(k.face[0]);
  // inside, in a corner: one per face; along an edge: two
  k = contacts(b, Vec3(-h + 0.15, -h + 0.1, -h + 0.12), r);
  EXPECT_EQ(k.wall, (std::vector<std::uint32_t>{0, 2, 4}));
  EXPECT_EQ(contacts(b, Vec3(0.3, h - 0.15, h - 0.1), r).wall.size(), 2u);
  // beyond the rim of an open box: the side's free edge, alone in the group there
  k = contacts(box(h, true), Vec3(h + 0.1, 0.3, h + 0.1), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 1u);
}

TEST(WallGroups, DividerStandingOnAFloor) {
  // a T-junction: the divider x = 0 (0 <= z <= 0.5, |y| <= 0.5) stands on the floor z = 0 with its
  // bottom edge inside the floor's face
  const double r = 0.2;
  const std::vector<Wall> t = {
      rectangle("floor", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 1, 1),
      rectangle("divider", Vec3(0, 0, 0.25), Vec3::UnitX(), Vec3::UnitY(), 0.5, 0.25)};
  // in the concave corner beside it: the floor and the divider's face
  Kept k = contacts(t, Vec3(0.15, 0.1, 0.12), r);
  EXPECT_EQ(k.wall, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_TRUE(k.face[0] && k.face[1]);
  // under the floor below the divider: the floor (the divider's bottom edge lies on it, closer)
  k = contacts(t, Vec3(0.05, 0.1, -0.15), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 0u);
  // exactly below it the two report the same point: one contact, the floor's face result
  k = contacts(t, Vec3(0.0, 0.1, -0.15), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 0u);
  EXPECT_TRUE(k.face[0]);
  // beside the divider's free end, low down: the floor and that end's edge (a convex edge)
  k = contacts(t, Vec3(0.0, 0.5 + 0.1, 0.06), r);
  EXPECT_EQ(k.wall, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_FALSE(k.face[1]);
}

TEST(WallGroups, CylinderClosedByADisk) {
  const double r = 0.2;
  Wall side;
  side.shape = WallShape::kAxisymmetric;
  side.rho0 = side.rho1 = 1;
  side.z1 = 1;
  side.group = 0;
  Wall top;
  top.shape = WallShape::kAxisymmetric;
  top.origin0 = Vec3(0, 0, 1);
  top.rho1 = 1;
  top.group = 0;
  std::vector<Wall> c = {side, top};
  for (Wall& w : c) w.move_to(0);
  // beyond the rim: one contact; over the disk next to the rim: the disk; beside the side: the side
  Kept k = contacts(c, Vec3(0, 1.1, 1.1), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_NEAR(k.distance[0], 0.1 * std::sqrt(2.0), 1e-15);
  k = contacts(c, Vec3(0.6, 0.75, 1.15), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 1u);
  k = contacts(c, Vec3(0.6, 0.9, 0.95), r);
  ASSERT_EQ(k.wall.size(), 1u);
  EXPECT_EQ(k.wall[0], 0u);
  // a container: the cylinder holding grains inside, closed by the disk as its floor: one contact
  // per face in the corner inside
  c[1].origin0 = c[1].origin = Vec3::Zero();
  c[0].side = WallSide::kInner;
  k = contacts(c, Vec3(0.6, 0.7, 0.1), r);
  EXPECT_EQ(k.wall, (std::vector<std::uint32_t>{0, 1}));
}

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

const char* kScenario = R"(
[simulation]
duration = 0.01
[materials.glass]
preset = "glass_beads"
[contact]
k_n = 1e4
[timestep]
dt = 2e-6

[[bodies]]
name = "turntable"
kind = "kinematic"
motion = { type = "rotation", angular_velocity = 2.0 }

[[walls]]
name = "floor"
type = "rectangle"
center = [0.0, 0.0, 0.0]
half_size = [0.05, 0.05]
material = "glass"
group = "box"
motion = { type = "oscillation", amplitude = 1e-3, frequency = 10.0 }

[[walls]]
name = "side"
type = "rectangle"
center = [0.05, 0.0, 0.05]
normal = [1.0, 0.0, 0.0]
u_axis = [0.0, 1.0, 0.0]
half_size = [0.05, 0.05]
material = "glass"
group = "box"
motion = { type = "oscillation", amplitude = 1e-3, frequency = 10.0 }

[[walls]]
name = "lid"
type = "disk"
center = [0.0, 0.0, 0.5]
radius = 0.05
material = "glass"
group = "lid"

[[walls]]
name = "table"
type = "disk"
center = [0.0, 0.0, -0.1]
radius = 0.1
material = "glass"
body = "turntable"

[[walls]]
name = "table_rim"
type = "cylinder"
base_center = [0.0, 0.0, -0.12]
radius = 0.1
height = 0.02
material = "glass"
body = "turntable"

[[grains.list]]
position = [0.0, 0.0, 0.1]
radius = 1e-3
material = "glass"
)";

TEST(WallGroups, ScenarioGroupKey) {
  const fs::path p = write_scenario("regolith_groups.toml", kScenario);
  const Scenario s = load_scenario(p, {});
  ASSERT_EQ(s.walls.size(), 5u);
  EXPECT_EQ(s.walls[0].group, 0);
  EXPECT_EQ(s.walls[1].group, 0);
  EXPECT_EQ(s.walls[2].group, 1);
  // a kinematic body's walls: a group of their own
  EXPECT_EQ(s.walls[3].group, 2);
  EXPECT_EQ(s.walls[4].group, 2);
  const std::vector<WallGroup> g = find_wall_groups(s.walls);
  ASSERT_EQ(g.size(), 2u);  // the lid is alone
  EXPECT_EQ(g[0].walls, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(g[1].walls, (std::vector<std::uint32_t>{3, 4}));
  fs::remove(p);

  auto refused = [](std::string text, const std::string& from, const std::string& to,
                    const std::string& key, const std::string& words) {
    text.replace(text.find(from), from.size(), to);
    const fs::path q = write_scenario("regolith_groups_bad.toml", text);
    try {
      load_scenario(q, {});
      ADD_FAILURE() << "accepted: " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    fs::remove(q);
  };
  // walls of one group must move alike
  refused(kScenario, "amplitude = 1e-3, frequency = 10.0 }\n\n[[walls]]\nname = \"lid\"",
          "amplitude = 2e-3, frequency = 10.0 }\n\n[[walls]]\nname = \"lid\"", "walls.1.motion",
          "must move alike");
  refused(kScenario, "group = \"lid\"", "group = \"\"", "walls.2.group", "must name");
  refused(kScenario, "body = \"turntable\"\n\n[[walls]]",
          "body = \"turntable\"\ngroup = \"box\"\n\n[[walls]]", "walls.3.group", "of a body");
  refused(kScenario, "name = \"lid\"\ntype = \"disk\"\ncenter = [0.0, 0.0, 0.5]\nradius = 0.05",
          "name = \"lid\"\ntype = \"mesh\"\nfile = \"geometry/unit_cube.obj\"", "walls.2.group",
          "mesh");
}

// A column of grains in a shaken, tall, open box of five rectangles (one group) with a free box
// of six rectangles (a body) dropped onto it: most grains are candidates of the group (its list
// spans several chunks of 256), contacts at faces, edges and corners, slots carried through
// rebuilds. With `resort_every` > 0 the grains are re-sorted into memory order that often.
std::unique_ptr<Simulation> make(int threads, std::int64_t resort_every = 0) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  const double h = 0.006, height = 0.13;  // m, half width and height of the container
  for (int i = 0; i < 640; ++i) {
    const Vec3 x(-0.0045 + 0.003 * (i % 4), -0.0045 + 0.003 * ((i / 4) % 4),
                 0.0016 + 0.003 * (i / 16));
    p.add(i, x, Vec3(u(rng) - 0.5, u(rng) - 0.5, -u(rng)) * 0.1, Vec3::Zero(),
          1.2e-3 + 2e-4 * u(rng), 2500, 0);
  }
  std::vector<Wall> walls = {
      rectangle("floor", Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), h, h),
      rectangle("x-", Vec3(-h, 0, height / 2), -Vec3::UnitX(), Vec3::UnitY(), h, height / 2),
      rectangle("x+", Vec3(h, 0, height / 2), Vec3::UnitX(), Vec3::UnitY(), h, height / 2),
      rectangle("y-", Vec3(0, -h, height / 2), -Vec3::UnitY(), Vec3::UnitX(), h, height / 2),
      rectangle("y+", Vec3(0, h, height / 2), Vec3::UnitY(), Vec3::UnitX(), h, height / 2)};
  for (Wall& w : walls) {
    w.motion.kind = MotionKind::kOscillation;
    w.motion.amplitude = 5e-4;
    w.motion.angular_frequency = 80;
  }
  const double a = 0.004;  // the body: a 8 mm box of 3000 kg/m^3 above the column
  const Vec3 centre(0.0005, -0.0003, 0.1245);
  for (Wall w : box(a, false, centre)) {
    w.group = -1;
    w.body = 0;
    w.name += "_body";
    walls.push_back(w);
  }
  BodySpec b;
  b.name = "head";
  b.mass = 3000 * 8 * a * a * a;
  b.com = centre;
  b.inertia = Mat3::Identity() * (b.mass * 4 * a * a / 6);
  b.velocity = Vec3(0, 0, -0.4);
  b.spin = Vec3(4, -3, 2);
  Material m = testing::material(0.5, 0.5, 0.6, 0.1);
  auto sim = std::make_unique<Simulation>(
      p, walls, std::vector<Material>{m},
      testing::contact(2e3, TangentialModel::kLinearHistory, RollingModel::kSds),
      std::vector<MaterialPairOverride>{}, [&] {
        SimulationSettings st = testing::settings(2e-5, Vec3(0, 0, -9.81), 3e-4, threads);
        st.resort_every = resort_every;
        return st;
      }());
  sim->attach_bodies(
      std::make_unique<RigidBodies>(std::vector<BodySpec>{b}, std::vector<JointSpec>{}));
  sim->initialize();
  return sim;
}

void expect_bit_identical(const Simulation& a, const Simulation& b) {
  testing::expect_grains_bit_identical(a.grains, b.grains);
  const BodyState x = a.bodies()->state(0), y = b.bodies()->state(0);
  EXPECT_EQ(std::memcmp(x.com.data(), y.com.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(x.spin.data(), y.spin.data(), sizeof(Vec3)), 0);
}

TEST(WallGroups, BitIdenticalForAnyThreadCountAndAcrossARestart) {
  const int n = 2000;
  std::vector<std::unique_ptr<Simulation>> runs;
  std::int64_t most_contacts = 0, body_contacts = 0;
  for (const int threads : {1, 2, 3, 4}) {
    runs.push_back(make(threads));
    for (int s = 0; s < n; ++s) {
      runs.back()->step();
      most_contacts = std::max(most_contacts, runs.back()->diagnostics().wall_contacts);
      if (threads == 1 && runs.back()->diagnostics().body_force[0].norm() > 0) ++body_contacts;
    }
  }
  std::printf("up to %lld grain-wall contacts in a step; the body touched grains in %lld steps\n",
              static_cast<long long>(most_contacts), static_cast<long long>(body_contacts));
  ASSERT_GT(runs[0]->neighbours().rebuilds, 3);
  ASSERT_GT(body_contacts, 100) << "the body must reach the grains";
  for (std::size_t k = 1; k < runs.size(); ++k) {
    SCOPED_TRACE(k + 1);
    expect_bit_identical(*runs[0], *runs[k]);
  }

  // restart at n/2 on 2 threads = the uninterrupted run
  auto first = make(2);
  for (int s = 0; s < n / 2; ++s) first->step();
  const fs::path path = fs::temp_directory_path() / "regolith_group_restart_test.h5";
  const CheckpointState state = first->checkpoint("test");
  ASSERT_EQ(state.groups.size(), 2u);
  ASSERT_EQ(state.groups[0].name, "floor");
  EXPECT_EQ(state.groups[1].name, "face0_body");
  std::printf("the container's candidate list: %zu grains\n", state.groups[0].state.grain.size());
  EXPECT_GT(state.groups[0].state.grain.size(), 256u) << "several chunks";
  write_checkpoint(path, state);
  first.reset();
  auto resumed = make(2);
  resumed->restore(read_checkpoint(path));
  for (int s = 0; s < n / 2; ++s) resumed->step();
  expect_bit_identical(*runs[1], *resumed);
  fs::remove(path);

  // a checkpoint without the group lists does not fit these walls
  CheckpointState stripped = state;
  stripped.groups[0].state.member.clear();
  EXPECT_THROW(make(2)->restore(stripped), InputError);
}

TEST(WallGroups, ContactRecordsNameTheirWall) {
  // the body's contacts are recorded under the member wall each belongs to, in wall order, then
  // grain order (the container, of prescribed motion, is not recorded)
  auto sim = make(2);
  sim->set_contact_recording(true);
  std::size_t most = 0;
  for (int s = 0; s < 1500; ++s) {
    sim->step();
    const std::vector<ContactRecord>& r = sim->contact_records();
    most = std::max(most, r.size());
    for (std::size_t k = 0; k < r.size(); ++k) {
      EXPECT_GE(r[k].wall, 5u);
      EXPECT_LT(r[k].wall, 11u);
      if (k > 0) {
        EXPECT_TRUE(r[k - 1].wall < r[k].wall ||
                    (r[k - 1].wall == r[k].wall && r[k - 1].grain < r[k].grain));
      }
    }
  }
  EXPECT_GT(most, 3u);
}

// Re-sorting carries the group lists (grains, their members, their slots) through the
// permutation: a run re-sorted every 3 steps follows the run never re-sorted grain by grain (by
// id) to round-off, the body too, and its contact records stay in wall, then grain order and
// name the same grains with the same forces. Not to the bit: after a re-sort the force sums of a
// grain with several contacts are taken in another order, and the shaken column amplifies that.
// Measured, max so far: positions 0 m to step 750, 3.1e-16 m at 1000, 1.7e-14 m at 1250 (4.6e-13
// at 1500); record forces (~0.03 N each) 1.1e-13 N at 1000, 1.8e-12 N at 1250. Hence 1250 steps
// and 1e-12 m, 1e-10 N. A slot carried to the wrong grain would be off by the order of its
// overlap, ~1e-5 m, and of a contact force, ~1e-2 N.
TEST(WallGroups, ResortKeepsTheTrajectoryAndTheRecords) {
  auto sorted = make(1, 3), plain = make(1, 0);
  sorted->set_contact_recording(true);
  plain->set_contact_recording(true);
  double worst = 0, worst_force = 0;
  std::size_t records = 0;
  for (int s = 1; s <= 1250; ++s) {
    sorted->step();
    plain->step();
    for (std::size_t i = 0; i < plain->grains.size(); ++i) {
      const std::size_t k = sorted->slot_of(plain->grains.id[i]);
      worst = std::max(worst, (sorted->grains.position[k] - plain->grains.position[i]).norm());
    }
    // the same contacts, by wall and grain id
    std::map<std::pair<std::uint32_t, std::int64_t>, Vec3> by_id;
    for (const ContactRecord& r : plain->contact_records())
      by_id.try_emplace({r.wall, plain->grains.id[r.grain]}, Vec3::Zero()).first->second += r.force;
    const std::vector<ContactRecord>& r = sorted->contact_records();
    for (std::size_t q = 0; q < r.size(); ++q) {
      if (q > 0) {
        ASSERT_TRUE(r[q - 1].wall < r[q].wall ||
                    (r[q - 1].wall == r[q].wall && r[q - 1].grain <= r[q].grain));
      }
      const auto it = by_id.find({r[q].wall, sorted->grains.id[r[q].grain]});
      ASSERT_NE(it, by_id.end()) << "a contact of the re-sorted run only";
      it->second -= r[q].force;
    }
    for (const auto& [key, f] : by_id) worst_force = std::max(worst_force, f.norm());
    records += r.size();
    if (s % 250 == 0)
      std::printf(
          "step %d: max position difference %.3e m, force difference %.3e N (%zu records)\n", s,
          worst, worst_force, records);
  }
  std::printf("%lld re-sorts, %zu contact records, max force difference %.3e N\n",
              static_cast<long long>(sorted->resorts()), records, worst_force);
  ASSERT_GT(sorted->resorts(), 20);
  ASSERT_GT(records, 1000u) << "the body touched grains";
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_force, 1e-10);
  EXPECT_LT((sorted->bodies()->com(0) - plain->bodies()->com(0)).norm(), 1e-12);
}

}  // namespace
}  // namespace regolith
