// Scenario reading of [[bodies]], mesh walls and [[joints]]: mass properties from a closed mesh
// and a density, kinematic bodies handing their motion to their walls, body and joint indices.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

const char* kScenario = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
[materials.glass]
preset = "glass_beads"
[contact]
k_n = 1e4
[timestep]
dt = 2e-6

[[bodies]]
name = "turntable"
kind = "kinematic"
motion = { type = "rotation", angular_velocity = 2.0, axis = [0.0, 0.0, 1.0] }

[[bodies]]
name = "spacecraft"
mass = 1280.0
centre_of_mass = [0.0, 0.0, 2.0]
principal_moments = [500.0, 600.0, 700.0]
velocity = [0.0, 0.0, -0.1]

[[bodies]]
name = "head"
density = 2000.0
spin = [0.0, 0.0, 1.0]

[[walls]]
name = "table"
type = "disk"
center = [0.0, 0.0, 0.0]
radius = 0.1
material = "glass"
body = "turntable"

[[walls]]
name = "spacecraft"
type = "shell"
center = [0.0, 0.0, 2.0]
radius = 0.5
side = "outer"
material = "glass"
body = "spacecraft"

[[walls]]
name = "head"
type = "mesh"
file = "geometry/unit_cube.obj"
scale = 0.1
position = [0.3, 0.2, 1.0]
rotation_axis = [0.0, 0.0, 1.0]
rotation_angle = 0.7
material = "glass"
body = "head"

[[walls]]
name = "head_rim"
type = "disk"
center = [0.3, 0.2, 0.95]
radius = 0.08
material = "glass"
body = "head"

[[joints]]
name = "arm"
type = "prismatic"
body_a = "spacecraft"
body_b = "head"
anchor = [0.3, 0.2, 1.5]
axis = [0.0, 0.0, -1.0]
lower = -0.15
upper = 0.0
force = { preload = 67.0 }

[[grains.list]]
position = [0.0, 0.0, 0.5]
radius = 1e-3
material = "glass"
)";

TEST(ScenarioBodies, BodiesWallsAndJointsAreRead) {
  const fs::path p = write_scenario("regolith_bodies.toml", kScenario);
  const Scenario s = load_scenario(p, {});
  ASSERT_EQ(s.body_names.size(), 3u);
  ASSERT_EQ(s.bodies.size(), 2u);  // the kinematic one is not integrated
  EXPECT_EQ(s.bodies[0].name, "spacecraft");
  EXPECT_EQ(s.bodies[1].name, "head");
  // the kinematic body's wall took its motion and belongs to no dynamic body
  EXPECT_EQ(s.walls[0].body, -1);
  EXPECT_EQ(s.walls[0].motion.kind, MotionKind::kRotation);
  EXPECT_DOUBLE_EQ(s.walls[0].motion.angular_velocity, 2.0);
  EXPECT_EQ(s.walls[1].body, 0);
  EXPECT_EQ(s.walls[2].body, 1);
  EXPECT_EQ(s.walls[3].body, 1);
  // given mass properties
  EXPECT_DOUBLE_EQ(s.bodies[0].mass, 1280.0);
  EXPECT_DOUBLE_EQ(s.bodies[0].inertia(1, 1), 600.0);
  // from the mesh: a 10 cm cube of 2000 kg/m^3, centred at its position, I = m a^2 / 6 about
  // any axis through its centre (a cube's inertia is isotropic, so the rotation cannot show)
  const BodySpec& head = s.bodies[1];
  EXPECT_NEAR(head.mass, 2.0, 1e-12);
  EXPECT_LT((head.com - Vec3(0.3, 0.2, 1.0)).norm(), 1e-12);
  EXPECT_LT((head.inertia - Mat3::Identity() * (2.0 * 0.01 / 6)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(head.spin.z(), 1.0);
  // the mesh wall is placed: a vertex of the file (0.5, 0.5, 0.5) m x 0.1, rotated, moved
  ASSERT_EQ(s.walls[2].shape, WallShape::kMesh);
  EXPECT_TRUE(s.walls[2].mesh->closed);
  EXPECT_LT((s.walls[2].origin0 - Vec3(0.3, 0.2, 1.0)).norm(), 1e-15);
  EXPECT_NEAR(s.walls[2].frame0(0, 0), std::cos(0.7), 1e-15);
  // the joint: dynamic indices, limits, force law
  ASSERT_EQ(s.joints.size(), 1u);
  EXPECT_EQ(s.joints[0].kind, JointKind::kPrismatic);
  EXPECT_EQ(s.joints[0].body_a, 0);
  EXPECT_EQ(s.joints[0].body_b, 1);
  EXPECT_DOUBLE_EQ(s.joints[0].lower, -0.15);
  EXPECT_DOUBLE_EQ(s.joints[0].law.preload, 67.0);
  EXPECT_LT((s.joints[0].axis - Vec3(0, 0, -1)).norm(), 1e-15);
  // the walls of dynamic bodies are not in the settled bed's fingerprint; the kinematic one is
  EXPECT_EQ(s.bed_inputs.find("spacecraft"), std::string::npos);
  EXPECT_NE(s.bed_inputs.find("table"), std::string::npos);
  fs::remove(p);
}

// A floor's contact with bodies (body_contact, body_k_n) makes no other settled bed: a bed saved
// before those keys existed, or for a run without bodies, is reused; a moved floor is not.
TEST(ScenarioBodies, BodyContactOfAPlaneIsNotInTheBedsFingerprint) {
  const fs::path p = fs::path(REGOLITH_SOURCE_DIR) / "scenarios" / "settle_bed.toml";
  const Scenario plain = load_scenario(p, {});
  const Scenario with_contact =
      load_scenario(p, {"walls.0.body_contact=true", "walls.0.body_k_n=5e4"});
  const Scenario moved = load_scenario(p, {"walls.0.point=[0.0,0.0,-0.01]"});
  ASSERT_TRUE(with_contact.walls[0].body_contact);
  EXPECT_EQ(with_contact.bed_inputs, plain.bed_inputs);
  EXPECT_NE(moved.bed_inputs, plain.bed_inputs);
  EXPECT_EQ(plain.bed_inputs.find("body_contact"), std::string::npos);
}

TEST(ScenarioBodies, JointToKinematicBodyIsRefused) {
  std::string text = kScenario;
  text.replace(text.find("body_a = \"spacecraft\""), 21, "body_a = \"turntable\" ");
  const fs::path p = write_scenario("regolith_bodies_bad.toml", text);
  try {
    load_scenario(p, {});
    ADD_FAILURE() << "a joint to a kinematic body was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joints.0.body_a"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

}  // namespace

// The hysteretic spring from the thesis' preset (assets/springs/tagsam_arm.toml, Eq. 3.11-3.12 in
// SI), one key overridden in the scenario; and a thruster triggered by the first contact.
TEST(ScenarioBodies, HystereticSpringPresetAndThrustersAreRead) {
  std::string text = kScenario;
  const std::string linear = "lower = -0.15\nupper = 0.0\nforce = { preload = 67.0 }\n";
  ASSERT_NE(text.find(linear), std::string::npos);
  text.replace(text.find(linear), linear.size(),
               "force = { law = \"hysteretic\", preset = \"tagsam_arm\", extend_f0 = 45.0 }\n"
               "[[thrusters]]\nbody = \"spacecraft\"\nforce = [0.0, 0.0, 20.0]\n"
               "point = [0.0, 0.1, 0.0]\ntrigger = \"first_contact\"\nstart = 1.0\n"
               "duration = 2.0\n");
  const fs::path p = write_scenario("regolith_bodies_spring.toml", text);
  const Scenario s = load_scenario(p, {});
  fs::remove(p);
  ASSERT_EQ(s.joints.size(), 1u);
  const JointSpec& j = s.joints[0];
  EXPECT_EQ(j.law_kind, AxialLawKind::kHysteretic);
  EXPECT_DOUBLE_EQ(j.spring.threshold, 67.0);
  EXPECT_DOUBLE_EQ(j.spring.compress_f0, 67.0);
  EXPECT_NEAR(j.spring.compressing(0.15), 81.0, 1e-12);   // Eq. 3.11 at 15 cm
  EXPECT_DOUBLE_EQ(j.spring.extend_f0, 45.0);             // the scenario's key over the preset's
  EXPECT_NEAR(j.spring.extend_slope * 0.15, 2.0, 1e-12);  // Eq. 3.12: 47 -> 49 N
  EXPECT_DOUBLE_EQ(j.spring.stroke, 0.15);
  EXPECT_DOUBLE_EQ(j.lower, -0.15);  // the stops follow from the stroke
  EXPECT_DOUBLE_EQ(j.upper, 0.0);
  ASSERT_EQ(s.thrusters.size(), 1u);
  const ThrusterSpec& t = s.thrusters[0];
  EXPECT_EQ(t.name, "thruster0");
  EXPECT_EQ(t.body, 0);
  EXPECT_EQ(t.trigger, ThrusterTrigger::kFirstContact);
  EXPECT_EQ(t.trigger_body, 0);  // its own body unless trigger_body is given
  EXPECT_DOUBLE_EQ(t.force.z(), 20.0);
  EXPECT_DOUBLE_EQ(t.point.y(), 0.1);
  EXPECT_DOUBLE_EQ(t.start, 1.0);
  EXPECT_DOUBLE_EQ(t.duration, 2.0);
  // on from the first contact + 1 s for 2 s
  EXPECT_FALSE(t.active(1.49, 0.5));
  EXPECT_TRUE(t.active(1.5, 0.5));
  EXPECT_TRUE(t.active(3.49, 0.5));
  EXPECT_FALSE(t.active(3.5, 0.5));
  EXPECT_FALSE(t.active(100.0, std::numeric_limits<double>::infinity()));
}

}  // namespace regolith
