// Body presets ([[bodies]] preset = "NAME", assets/bodies/NAME.toml): a preset body reads as the
// same body written out by hand, its position moves every wall and the centre of mass, the
// scenario's mass properties override the preset's, and the TAGSAM head's mesh is a closed solid
// of the primitives' extent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/scenario_file.hpp"
#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "sim/scenario_fingerprint.hpp"
#include "walls/mesh.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;
using testing::ScenarioFile;

const std::string kHeader = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, -9.81]
[materials.aluminium]
preset = "aluminium"
[contact]
k_n = 1e4
[timestep]
dt = 2e-6
[[grains.list]]
position = [0.0, 0.0, 0.002]
radius = 1e-3
material = "aluminium"
)";

std::string head_with_preset(const std::string& position, const std::string& extra = "") {
  return kHeader + R"(
[[bodies]]
name = "head"
preset = "tagsam_head"
material = "aluminium"
velocity = [0.0, 0.0, -0.1]
spin = [0.0, 0.0, 0.2]
position = )" +
         position + "\n" + extra;
}

// The same head written out: the six surfaces of assets/bodies/tagsam_head.toml, each moved to
// (0.1, -0.2, 0.5) by hand, with the preset's mass properties (its centre of mass moved alike).
const std::string kHandWritten = kHeader + R"(
[[bodies]]
name = "head"
mass = 20.0
centre_of_mass = [0.1, -0.2, 0.552192155214673346]
principal_moments = [0.16253882514131685, 0.16253882514131685, 0.2636630190814675]
velocity = [0.0, 0.0, -0.1]
spin = [0.0, 0.0, 0.2]

[[walls]]
name = "head_outer"
type = "cylinder"
base_center = [0.1, -0.2, 0.5]
radius = 0.15
height = 0.1
material = "aluminium"
body = "head"

[[walls]]
name = "head_inner"
type = "cylinder"
base_center = [0.1, -0.2, 0.5]
radius = 0.075
height = 0.1
material = "aluminium"
body = "head"

[[walls]]
name = "head_taper"
type = "cone"
base_center = [0.1, -0.2, 0.5]
radius = 0.045
radius_top = 0.065
height = 0.1
material = "aluminium"
body = "head"

[[walls]]
name = "head_bottom_ring"
type = "disk"
center = [0.1, -0.2, 0.5]
radius = 0.15
inner_radius = 0.075
material = "aluminium"
body = "head"

[[walls]]
name = "head_taper_bottom"
type = "disk"
center = [0.1, -0.2, 0.5]
radius = 0.045
material = "aluminium"
body = "head"

[[walls]]
name = "head_top"
type = "disk"
center = [0.1, -0.2, 0.6]
radius = 0.15
material = "aluminium"
body = "head"
)";

Scenario load(const std::string& name, const std::string& text) {
  ScenarioFile f(name, text);
  return load_scenario(f, {});
}

void expect_same_wall(const Wall& a, const Wall& b, double tol) {
  SCOPED_TRACE(a.name);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.side, b.side);
  EXPECT_EQ(a.material, b.material);
  EXPECT_EQ(a.body, b.body);
  EXPECT_EQ(a.group, b.group);
  EXPECT_LE((a.origin0 - b.origin0).norm(), tol);
  EXPECT_EQ(a.frame0, b.frame0);
  EXPECT_EQ(a.rho0, b.rho0);
  EXPECT_EQ(a.rho1, b.rho1);
  EXPECT_EQ(a.z0, b.z0);
  EXPECT_EQ(a.z1, b.z1);
  EXPECT_EQ(a.shell_radius, b.shell_radius);
}

TEST(BodyPresets, ExpandsToTheHandWrittenBody) {
  const Scenario preset = load("preset_head", head_with_preset("[0.1, -0.2, 0.5]"));
  const Scenario hand = load("hand_head", kHandWritten);
  ASSERT_EQ(preset.walls.size(), 6u);
  ASSERT_EQ(hand.walls.size(), 6u);
  // 0.5 + 0.1 and 0.5 + 0.0521... differ from the literals by the last bit at most
  for (std::size_t k = 0; k < 6; ++k) expect_same_wall(preset.walls[k], hand.walls[k], 1e-15);
  ASSERT_EQ(preset.bodies.size(), 1u);
  const BodySpec &a = preset.bodies[0], &b = hand.bodies[0];
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_LE((a.com - b.com).norm(), 1e-15);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.gravity, b.gravity);
}

TEST(BodyPresets, PositionMovesEveryWallAndTheCentreOfMass) {
  const Vec3 p(0.3, -1.25, 2.0);
  for (const char* shape : {"primitives", "mesh"}) {
    SCOPED_TRACE(shape);
    const std::string extra = std::string("shape = \"") + shape + "\"\n";
    const Scenario at0 = load("preset_at0", head_with_preset("[0.0, 0.0, 0.0]", extra));
    const Scenario atp = load("preset_atp", head_with_preset("[0.3, -1.25, 2.0]", extra));
    ASSERT_EQ(at0.walls.size(), atp.walls.size());
    ASSERT_EQ(at0.walls.size(), std::string(shape) == "mesh" ? 1u : 6u);
    for (std::size_t k = 0; k < at0.walls.size(); ++k) {
      const Wall &a = at0.walls[k], &b = atp.walls[k];
      EXPECT_LE((b.origin0 - a.origin0 - p).norm(), 1e-15) << a.name;
      EXPECT_EQ(a.frame0, b.frame0);
      if (a.shape == WallShape::kMesh) {
        EXPECT_EQ(a.mesh->mesh.vertices, b.mesh->mesh.vertices);
      }
    }
    EXPECT_LE((atp.bodies[0].com - at0.bodies[0].com - p).norm(), 1e-15);
    // the preset frame's origin is the head's lowest point: the first wall starts at z = 0
    EXPECT_EQ(at0.walls[0].origin0, Vec3::Zero());
  }
}

TEST(BodyPresets, ScenarioMassPropertiesOverrideThePresets) {
  const Scenario s = load("preset_override", head_with_preset("[0.0, 0.0, 1.0]", R"(mass = 25.0
centre_of_mass = [0.0, 0.0, 0.04]
)"));
  const BodySpec& b = s.bodies[0];
  EXPECT_EQ(b.mass, 25.0);
  EXPECT_EQ(b.com, Vec3(0.0, 0.0, 1.04));          // the override is in the preset's frame, too
  EXPECT_EQ(b.inertia(2, 2), 0.2636630190814675);  // the preset's, not overridden
}

TEST(BodyPresets, KinematicPresetHandsItsMotionToItsWalls) {
  const Scenario s = load("preset_kinematic", kHeader + R"(
[[bodies]]
name = "craft"
kind = "kinematic"
preset = "osiris_rex"
material = "aluminium"
position = [0.0, 0.0, 4.0]
motion = { type = "constant_velocity", velocity = [0.0, 0.0, -0.1] }
)");
  ASSERT_EQ(s.walls.size(), 1u);
  EXPECT_TRUE(s.bodies.empty());
  EXPECT_EQ(s.walls[0].name, "craft_bus");
  EXPECT_EQ(s.walls[0].body, -1);
  EXPECT_EQ(s.walls[0].motion.kind, MotionKind::kConstantVelocity);
  EXPECT_EQ(s.walls[0].origin0, Vec3(0.0, 0.0, 4.0));
  EXPECT_EQ(s.walls[0].shell_radius, 1.6);
}

TEST(BodyPresets, RefusesDensityAndWallNamesThatCollide) {
  EXPECT_THROW(load("preset_density", head_with_preset("[0.0, 0.0, 1.0]", "density = 2700.0\n")),
               InputError);
  try {
    load("preset_collide", head_with_preset("[0.0, 0.0, 1.0]") + R"(
[[walls]]
name = "head_top"
type = "plane"
point = [0.0, 0.0, 0.0]
material = "aluminium"
)");
    FAIL() << "a scenario wall named as a preset's wall must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another wall has this name"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tagsam_head.toml"), std::string::npos);
  }
}

// A preset beside the scenario (SCENARIO_DIR/assets/bodies/) is found first; an edit of its walls
// changes the restart fingerprint's "walls" part, though the scenario's text is the same.
TEST(BodyPresets, PresetBesideTheScenarioAndItsWallsInTheFingerprint) {
  const fs::path dir =
      fs::temp_directory_path() / ("regolith_preset_" + std::to_string(::getpid()));
  fs::create_directories(dir / "assets" / "bodies");
  auto write_preset = [&](double radius) {
    std::ofstream(dir / "assets" / "bodies" / "plate.toml")
        << "mass = 2.0\ncentre_of_mass = [0.0, 0.0, 0.0]\nprincipal_moments = [1.0, 1.0, 1.5]\n"
           "[[walls]]\nname = \"face\"\ntype = \"disk\"\ncenter = [0.0, 0.0, 0.0]\nradius = "
        << radius << "\n";
  };
  const std::string text = kHeader + R"(
[[bodies]]
name = "plate"
preset = "plate"
material = "aluminium"
position = [0.0, 0.0, 1.0]
)";
  std::ofstream(dir / "s.toml") << text;
  const Particles none;
  const DerivedTimestep d;
  write_preset(0.1);
  const Scenario a = load_scenario(dir / "s.toml", {});
  write_preset(0.2);
  const Scenario b = load_scenario(dir / "s.toml", {});
  fs::remove_all(dir);
  ASSERT_EQ(a.walls.size(), 1u);
  EXPECT_EQ(a.walls[0].name, "plate_face");
  EXPECT_EQ(a.walls[0].rho1, 0.1);
  EXPECT_EQ(b.walls[0].rho1, 0.2);
  EXPECT_EQ(
      fingerprint_differences(scenario_fingerprint(a, none, d), scenario_fingerprint(b, none, d)),
      std::vector<std::string>{"walls"});
}

// The mesh of [shapes.mesh]: closed, and spanning what the primitives span (outer radius 0.15 m,
// z from 0 to the height 0.1 m) within its wall thickness (4 mm).
TEST(BodyPresets, TagsamHeadMeshIsClosedWithThePrimitivesExtent) {
  const TriangleMesh m = load_mesh(fs::path(REGOLITH_SOURCE_DIR) / "geometry" / "tagsam_head.obj");
  EXPECT_TRUE(is_closed(m));
  Vec3 lo = m.vertices[0], hi = m.vertices[0];
  double r_max = 0;
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    r_max = std::max(r_max, std::hypot(v.x(), v.y()));
  }
  const double thickness = 0.004, radius = 0.15, height = 0.1;
  EXPECT_NEAR(r_max, radius, thickness);
  EXPECT_NEAR(lo.z(), 0.0, thickness);
  EXPECT_NEAR(hi.z(), height, thickness);
  EXPECT_NEAR(lo.x(), -radius, thickness);
  EXPECT_NEAR(hi.y(), radius, thickness);
  // a solid, not a surface: the divergence theorem gives a positive volume, less than the
  // cylinder that holds it and more than its outer wall alone
  const MassProperties mp = mass_properties(m, 1.0);
  EXPECT_GT(mp.volume, 2 * 3.14159 * radius * thickness * height * 0.9);
  EXPECT_LT(mp.volume, 3.14159 * radius * radius * height);
}

// MASCOT (assets/bodies/mascot.toml): its moments are those of the uniform solid its sharp box
// mesh bounds (the divergence theorem at density mass / volume, to round-off), both meshes are
// closed, and rounding the edges by 1 cm changes the box's moments by under 2% (the corners'
// mass is what goes).
TEST(BodyPresets, MascotIsAUniformTenKilogramBoxOfItsMesh) {
  for (const char* shape : {"box", "rounded"}) {
    SCOPED_TRACE(shape);
    const Scenario s = load(std::string("mascot_") + shape, kHeader + R"(
[[bodies]]
name = "mascot"
preset = "mascot"
material = "aluminium"
position = [0.0, 0.0, 0.5]
shape = ")" + shape + "\"\n");
    ASSERT_EQ(s.bodies.size(), 1u);
    const BodySpec& b = s.bodies[0];
    EXPECT_EQ(b.mass, 10.0);
    EXPECT_LE((b.com - Vec3(0.0, 0.0, 0.5)).norm(), 1e-15);
    const TriangleMesh box =
        load_mesh(fs::path(REGOLITH_SOURCE_DIR) / "geometry" / "mascot_box.obj");
    const TriangleMesh own = load_mesh(fs::path(REGOLITH_SOURCE_DIR) / "geometry" /
                                       (std::string("mascot_") + shape + ".obj"));
    EXPECT_TRUE(is_closed(own));
    const double density = 10.0 / (0.3 * 0.3 * 0.2);  // kg/m^3
    const MassProperties sharp = mass_properties(box, density);
    EXPECT_NEAR(sharp.mass, 10.0, 1e-12);
    const MassProperties mp = mass_properties(own, density);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b.inertia(k, k), sharp.inertia_about_com(k, k), 1e-14);
      EXPECT_NEAR(mp.inertia_about_com(k, k), b.inertia(k, k), 0.02 * b.inertia(k, k));
      for (int l = 0; l < 3; ++l) {
        if (l != k) {
          EXPECT_NEAR(mp.inertia_about_com(k, l), 0.0, 1e-14);
        }
      }
    }
  }
}

}  // namespace
}  // namespace regolith
