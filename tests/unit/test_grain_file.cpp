// Grain files (grains.file, regolith export-bed): a CSV table and a LAMMPS data file of
// atom_style sphere are read to the numbers they hold, bad files are refused naming the file,
// line and column, the grains take their ids after the bed, are checked for initial overlaps
// and start in memory order, and what write_grain_file writes reads back bit-identical.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/error.hpp"
#include "io/grain_file.hpp"
#include "io/scenario_reader.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;

class GrainFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("regolith_test_grain_file_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // The message of the InputError that reading `name` (holding `text`) raises.
  std::string error_of(const std::string& name, const std::string& text) const {
    const fs::path p = write(name, text);
    try {
      read_grain_file(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  }
  // A scenario beside the grain files: two materials, a floor, and `grains` as its [grains].
  fs::path scenario(const std::string& grains) const {
    return write("s.toml", R"(
[simulation]
duration = 0.001
gravity = [0.0, 0.0, -9.81]
[materials.glass]
preset = "glass_beads"
[materials.steel]
preset = "steel"
[contact]
k_n = 1e4
[timestep]
dt = 2e-6
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
material = "glass"
[grains]
)" + grains);
  }
  std::string scenario_error(const std::string& grains) const {
    try {
      load_scenario(scenario(grains), {});
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  }
  fs::path dir_;
};

double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * kPi * r * r * r;
}

const char* kCsv = R"(# four grains, SI units
id, x, y, z, radius, density, vx, vy, vz, wx, wy, wz, material
7, 0.01, 0.02, 0.0015, 1.5e-3, 2500, 0.1, -0.2, 0.3, 1, 2, 3, glass
3, 0.015, 0.02, 0.0012, 1.2e-3, 2650.5, 0, 0, 0, 0, 0, 0, steel

4, -0.01, 0.0, 1.0e-3, 1.0e-3, 7600, 0, 0, -1.5, 0, 0, 10, "steel"
10, 0.0, -0.01, 2.5e-3, 2.0e-3, 1150, 0, 0, 0, 0, 0, 0, glass
)";

TEST_F(GrainFileTest, CsvIsReadToTheNumbersInTheFile) {
  const fs::path p = write("bed.csv", kCsv);
  const GrainFile f = read_grain_file(p);
  EXPECT_EQ(f.format, GrainFile::Format::kCsv);
  EXPECT_TRUE(f.has_material_column);
  ASSERT_EQ(f.grains.size(), 4u);
  const FileGrain& a = f.grains[0];  // in the file's order, not sorted by id
  EXPECT_EQ(a.id, 7);
  EXPECT_EQ(a.line, 3u);
  EXPECT_EQ(a.position, Vec3(0.01, 0.02, 0.0015));
  EXPECT_EQ(a.radius, 1.5e-3);
  EXPECT_EQ(a.density, 2500.0);
  EXPECT_EQ(a.velocity, Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(a.spin, Vec3(1, 2, 3));
  EXPECT_EQ(a.material, "glass");
  EXPECT_EQ(f.grains[1].density, 2650.5);
  EXPECT_EQ(f.grains[2].line, 6u);           // the blank line counts
  EXPECT_EQ(f.grains[2].material, "steel");  // quotes stripped
  EXPECT_EQ(f.grains[2].spin, Vec3(0, 0, 10));
  EXPECT_EQ(f.grains[3].id, 10);

  // in a scenario: materials by name, masses from the file's densities (not the presets')
  const Scenario s = load_scenario(scenario("file = \"bed.csv\"\n"), {});
  ASSERT_EQ(s.file_grains.size(), 4u);
  EXPECT_EQ(s.grains_file, "bed.csv");
  EXPECT_EQ(s.file_grains[0].material, s.material_index.at("glass"));
  EXPECT_EQ(s.file_grains[1].material, s.material_index.at("steel"));
  const Particles p2 = grain_masses(s);
  ASSERT_EQ(p2.size(), 4u);
  const double rho[] = {2500, 2650.5, 7600, 1150}, r[] = {1.5e-3, 1.2e-3, 1.0e-3, 2.0e-3};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p2.radius[i], r[i]);
    EXPECT_DOUBLE_EQ(p2.mass[i], 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i] * rho[i]) << i;
  }
  EXPECT_DOUBLE_EQ(p2.mass[0], 3.534291735288517e-05);  // 2500 kg/m^3 x 4/3 pi (1.5 mm)^3
}

TEST_F(GrainFileTest, CsvWithoutOptionalColumnsTakesZeroMotionAndOneMaterial) {
  write("bed.csv", "x,y,z,radius,density\n0,0,0.002,1e-3,2500\n0.005,0,0.002,1e-3,2600\n");
  const GrainFile f = read_grain_file(dir_ / "bed.csv");
  ASSERT_EQ(f.grains.size(), 2u);
  EXPECT_FALSE(f.has_material_column);
  EXPECT_EQ(f.grains[1].id, 2);  // the data row's number
  EXPECT_EQ(f.grains[1].velocity, Vec3::Zero());
  EXPECT_EQ(f.grains[1].spin, Vec3::Zero());
  const Scenario s = load_scenario(scenario("file = \"bed.csv\"\nfile_material = \"steel\"\n"), {});
  ASSERT_EQ(s.file_grains.size(), 2u);
  EXPECT_EQ(s.file_grains[1].material, s.material_index.at("steel"));
  EXPECT_EQ(s.file_grains[1].density, 2600.0);
}

// Written as LAMMPS' write_data writes it (title with units, type comment, Pair Coeffs section),
// with image flags, ids out of order and the Velocities in yet another order.
const char* kData =
    R"(LAMMPS data file via write_data, version 29 Sep 2021, timestep = 2000, units = si

3 atoms
2 atom types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
0.0 0.1 zlo zhi

Pair Coeffs # granular

1 hooke 20000 0 tangential linear_history 5714 0 0.5
2 hooke 20000 0 tangential linear_history 5714 0 0.5

Atoms # sphere

12 1 0.003 2500 0.01 0.02 0.0015 0 0 0
5 2 0.0024 7600 -0.01 0.0 0.0012 0 0 0  # an impactor
9 1 0.002 2650 0.0 -0.01 0.001 0 0 0

Velocities

9 0 0 0 0 0 0
12 0.1 -0.2 0.3 1 2 3
5 0 0 -1.5 0 0 10
)";

TEST_F(GrainFileTest, LammpsDataIsReadToTheNumbersInTheFile) {
  const GrainFile f = read_grain_file(write("bed.data", kData));
  EXPECT_EQ(f.format, GrainFile::Format::kLammpsData);
  EXPECT_EQ(f.atom_types, 2);
  ASSERT_EQ(f.grains.size(), 3u);
  const FileGrain& a = f.grains[0];
  EXPECT_EQ(a.id, 12);
  EXPECT_EQ(a.type, 1);
  EXPECT_EQ(a.line, 17u);
  EXPECT_EQ(a.radius, 1.5e-3);  // half the diameter
  EXPECT_EQ(a.density, 2500.0);
  EXPECT_EQ(a.position, Vec3(0.01, 0.02, 0.0015));
  EXPECT_EQ(a.velocity, Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(a.spin, Vec3(1, 2, 3));
  EXPECT_EQ(f.grains[1].id, 5);
  EXPECT_EQ(f.grains[1].type, 2);
  EXPECT_EQ(f.grains[1].radius, 1.2e-3);
  EXPECT_EQ(f.grains[1].velocity, Vec3(0, 0, -1.5));
  EXPECT_EQ(f.grains[1].spin, Vec3(0, 0, 10));
  EXPECT_EQ(f.grains[2].velocity, Vec3::Zero());

  // types map to materials through grains.file_types, or all take grains.file_material
  const Scenario s =
      load_scenario(scenario("file = \"bed.data\"\nfile_types = [\"glass\", \"steel\"]\n"), {});
  ASSERT_EQ(s.file_grains.size(), 3u);
  EXPECT_EQ(s.file_grains[0].material, s.material_index.at("glass"));
  EXPECT_EQ(s.file_grains[1].material, s.material_index.at("steel"));
  const Particles p = grain_masses(s);
  EXPECT_DOUBLE_EQ(p.mass[1], 4.0 / 3.0 * M_PI * std::pow(1.2e-3, 3) * 7600);
  EXPECT_DOUBLE_EQ(p.mass[2], 4.0 / 3.0 * M_PI * 1e-9 * 2650);
  const Scenario one =
      load_scenario(scenario("file = \"bed.data\"\nfile_material = \"steel\"\n"), {});
  for (const GrainSpec& g : one.file_grains) EXPECT_EQ(g.material, one.material_index.at("steel"));
}

// Image flags unwrap a position with the file's box, as LAMMPS unwraps it: x + nx Lx + ny xy +
// nz xz, y + ny Ly + nz yz, z + nz Lz (a box 0.1 x 0.2 x 0.3 m, tilted xy = 0.01, xz = 0.02,
// yz = 0.03); without box lines LAMMPS' default box, 1 m along each axis.
TEST_F(GrainFileTest, LammpsImageFlagsUnwrapWithTheFilesBox) {
  const GrainFile f = read_grain_file(write("periodic.data", R"(image flags of a periodic run

2 atoms
1 atom types
0.0 0.1 xlo xhi
-0.1 0.1 ylo yhi
0.0 0.3 zlo zhi
0.01 0.02 0.03 xy xz yz

Atoms # sphere

1 1 0.002 2500 0.05 0.01 0.002 0 0 0
2 1 0.002 2500 0.05 0.01 0.002 2 -1 1
)"));
  ASSERT_EQ(f.grains.size(), 2u);
  EXPECT_EQ(f.grains[0].position, Vec3(0.05, 0.01, 0.002));
  const Vec3 expected(0.05 + 2 * 0.1 - 1 * 0.01 + 1 * 0.02, 0.01 - 1 * 0.2 + 1 * 0.03,
                      0.002 + 1 * 0.3);
  EXPECT_LT((f.grains[1].position - expected).norm(), 1e-15);
  const GrainFile d = read_grain_file(write("default_box.data", R"(no box lines

1 atoms
1 atom types

Atoms

1 1 0.002 2500 0.25 0.0 0.0 -1 0 3
)"));
  EXPECT_EQ(d.grains[0].position, Vec3(-0.75, 0.0, 3.0));
}

TEST_F(GrainFileTest, PeerBenchmarkBedIsRead) {
  // the layout tests/bench/peers/gen_bed.py writes for LAMMPS and LIGGGHTS: no style comment,
  // no image flags, no Velocities section
  const GrainFile f = read_grain_file(write("init.data", R"(regolith peer benchmark bed: N=2 box=0.2

2 atoms
2 atom types

0.0 0.2 xlo xhi
0.0 0.2 ylo yhi
0.0 0.86 zlo zhi

Atoms

1 1 9.123456789e-03 2500.0 5.6e-03 5.6e-03 5.6e-03
2 1 1.0e-02 2500.0 1.68e-02 5.6e-03 5.6e-03
)"));
  ASSERT_EQ(f.grains.size(), 2u);
  EXPECT_EQ(f.grains[0].radius, 0.5 * 9.123456789e-03);
  EXPECT_EQ(f.grains[1].position, Vec3(1.68e-02, 5.6e-03, 5.6e-03));
  EXPECT_EQ(f.grains[1].velocity, Vec3::Zero());
}

TEST_F(GrainFileTest, BadFilesAreRefusedNamingLineAndColumn) {
  const std::string h = "x,y,z,radius,density\n";
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const std::string header = "t\n\n2 atoms\n1 atom types\n\nAtoms # sphere\n\n";
  const Case cases[] = {
      {"bed.txt", h + "0,0,0,1,1\n", "unknown extension \".txt\""},
      {"a.csv", "x,y,z,radius\n0,0,0,1\n", "line 1: the header has no column \"density\""},
      {"b.csv", "x,y,z,radius,density,colour\n", "column 6: unknown column \"colour\""},
      {"c.csv", "x,y,z,radius,density,vx\n0,0,0,1,1,0\n", "columns vx, vy, vz come together"},
      {"d.csv", h + "0,0,0,1e-3,2500\n0,0,0.1,abc,2500\n",
       "line 3, column 4 (radius): \"abc\" is not a number"},
      {"e.csv", h + "0,0,0,-1e-3,2500\n", "line 2, column 4 (radius) = -1e-3: must be > 0 (m)"},
      {"f.csv", h + "0,0,0,1e-3,0\n", "line 2, column 5 (density) = 0: must be > 0 (kg/m^3)"},
      {"g.csv", h + "0,nan,0,1e-3,2500\n", "line 2, column 2 (y) = nan: must be a finite number"},
      {"h.csv", h + "0,0,inf,1e-3,2500\n", "line 2, column 3 (z) = inf: must be a finite number"},
      {"i.csv", h + "0,0,0,1e-3\n", "line 2: 4 fields, but the header (line 1) names 5 columns"},
      {"j.csv", "id," + h + "1,0,0,0,1e-3,1\n2,1,0,0,1e-3,1\n1,2,0,0,1e-3,1\n",
       "line 4, column 1 (id) = 1: duplicate id (first on line 2)"},
      {"k.csv", "# only a comment\n", "the file is empty"},
      {"l.csv", h, "no grains: the header (line 1) is followed by no data rows"},
      {"a.data", header + "1 1 0.002 2500 0 0 0\n",
       "the header says 2 atoms, but the Atoms "
       "section has 1 lines"},
      {"b.data", header + "1 1 0.002 2500 0 0 0\n1 1 0.002 2500 0 0 1\n",
       "line 9, column 1 (atom-ID) = 1: duplicate id (first on line 8)"},
      {"c.data", header + "1 1 0.002 2500 0 0 0\n2 1 0 2500 0 0 1\n",
       "line 9, column 3 (diameter) = 0: must be > 0"},
      {"d.data", header + "1 1 0.002 2500 0 0 0\n2 1 0.002 -5 0 0 1\n",
       "line 9, column 4 (density) = -5: must be > 0"},
      {"e.data", header + "1 1 0.002 2500 0 0 0 0 0 0\n2 1 0.002 2500 0 0 1 0.5 0 0\n",
       "line 9, column 8 (nx): \"0.5\" is not an integer"},
      {"f.data", header + "1 1 0.002 2500 0 0 0\n2 2 0.002 2500 0 0 1\n",
       "line 9, column 2 (atom-type) = 2: must lie in 1..1"},
      {"g.data", header + "1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0.x 1\n",
       "line 9, column 6 (y): \"0.x\" is not a number"},
      {"h.data", header + "1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0\n", "line 9: 6 values"},
      {"i.data", "t\n\n2 atoms\n1 atom types\n\nAtoms # atomic\n\n1 1 0 0 0\n2 1 1 0 0\n",
       "line 6: the Atoms section is of atom_style 'atomic'"},
      {"j.data", "t, units = lj\n\n2 atoms\n", "line 1: the file was written in LAMMPS units 'lj'"},
      {"k.data",
       header + "1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 1\n\nVelocities\n\n1 0 0 0 0 0 0\n",
       "line 11: the header says 2 atoms, but the Velocities section has 1 lines"},
      {"l.data",
       header + "1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 1\n\nVelocities\n\n1 0 0 0 0 0 0\n3 0 0 "
                "0 0 0 0\n",
       "line 14, column 1 (atom-ID) = 3: no atom has this id"},
      {"m.data", header + "1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 1\n\nMasses\n\n1 1.0\n",
       "line 11: section 'Masses' is not read"},
      {"n.data", "t\n\n2 atoms\n\nAtoms\n\n1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 1\n",
       "no 'N atom types' line"},
      {"o.data", "t\n\n2 atoms\n1 atom types\n3 bonds\n",
       "line 5: 'bonds' = 3: regolith reads "
       "spherical grains only"},
      {"p.data", "t\n\n2 atoms\n1 atom types\n\nAtoms\n1 1 0.002 2500 0 0 0\n",
       "line 7: the line after the section keyword 'Atoms' (line 6) must be blank"},
      {"q.data", "t\n\n2 atoms\n1 atom types\n", "no Atoms section"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of(c.name, c.text);
    EXPECT_NE(m.find(c.message), std::string::npos) << c.name << ": " << m;
    EXPECT_NE(m.find((dir_ / c.name).string()), std::string::npos) << c.name << ": " << m;
  }
  try {
    read_grain_file(dir_ / "missing.csv");
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv: cannot open the file"), std::string::npos)
        << e.what();
  }
}

TEST_F(GrainFileTest, ScenarioKeysAreChecked) {
  write("named.csv",
        "x,y,z,radius,density,material\n0,0,0.002,1e-3,2500,glass\n"
        "0.01,0,0.002,1e-3,2500,sand\n");
  write("plain.csv", "x,y,z,radius,density\n0,0,0.002,1e-3,2500\n");
  write("two.data",
        "t\n\n2 atoms\n2 atom types\n\nAtoms\n\n1 1 0.002 2500 0 0 0.002\n"
        "2 2 0.002 2500 0.01 0 0.002\n");
  struct Case {
    std::string grains;
    const char* message;
  };
  const Case cases[] = {
      {"file = \"nowhere.csv\"\n", "key 'grains.file' = \"nowhere.csv\": no such grain file"},
      {"file = \"named.csv\"\n",
       "named.csv: line 3: unknown material \"sand\" (defined: glass, steel)"},
      {"file = \"plain.csv\"\n",
       "key 'grains.file' = 'plain.csv': the file has no \"material\" "
       "column: give grains.file_material"},
      {"file = \"named.csv\"\nfile_material = \"glass\"\n",
       "key 'grains.file_material' = 'glass': the file has a \"material\" column"},
      {"file = \"plain.csv\"\nfile_types = [\"glass\"]\n",
       "key 'grains.file_types' = [ 'glass' ]: maps LAMMPS atom types"},
      {"file = \"two.data\"\n",
       "give grains.file_material = \"NAME\" (every grain) or "
       "grains.file_types"},
      {"file = \"two.data\"\nfile_types = [\"glass\"]\n",
       "two.data: line 9: atom type 2, but grains.file_types names 1 type(s)"},
      {"file = \"two.data\"\nfile_types = [\"glass\", \"basalt\"]\n",
       "names an unknown material \"basalt\""},
      {"file = \"two.data\"\nfile_material = \"glass\"\nfile_types = [\"glass\"]\n", "not both"},
      {"file_material = \"glass\"\n[[grains.list]]\nposition = [0.0, 0.0, 0.1]\nradius = 1e-3\n"
       "material = \"glass\"\n",
       "key 'grains.file_material' = 'glass': belongs to grains.file, which is not given"},
  };
  for (const Case& c : cases) {
    const std::string m = scenario_error(c.grains);
    EXPECT_NE(m.find(c.message), std::string::npos) << c.grains << "\n -> " << m;
  }
}

TEST_F(GrainFileTest, FileGrainsComeAfterTheBedAndAreCheckedForOverlaps) {
  write("bed.csv", "x,y,z,radius,density\n0.0,0,0.0011,1e-3,2500\n0.003,0,0.0011,1e-3,2500\n");
  const std::string listed =
      "[[grains.list]]\nname = \"ball\"\nposition = [0.0, 0.0, 0.01]\nradius = 2e-3\n"
      "material = \"steel\"\n";
  {
    Scenario s =
        load_scenario(scenario("file = \"bed.csv\"\nfile_material = \"glass\"\n" + listed), {});
    const regolith::Setup setup = build_setup(s, 1, {});
    ASSERT_EQ(setup.sim->grains.size(), 3u);
    EXPECT_EQ(setup.bed_grains, 2u);  // file grains count as bed grains (probe surfaces)
    ASSERT_EQ(setup.named_grain.size(), 1u);
    EXPECT_EQ(setup.named_grain[0], 2);  // ids follow the sources; slots are in memory order
    EXPECT_EQ(setup.sim->grains.position[setup.sim->slot_of(1)], Vec3(0.003, 0, 0.0011));
  }
  // two file grains 1.5 mm apart (radii 1 mm), and a file grain through the floor
  for (const char* text :
       {"x,y,z,radius,density\n0.0,0,0.0011,1e-3,2500\n0.0015,0,0.0011,1e-3,2500\n",
        "x,y,z,radius,density\n0.0,0,0.0005,1e-3,2500\n"}) {
    write("bad.csv", text);
    Scenario s = load_scenario(scenario("file = \"bad.csv\"\nfile_material = \"glass\"\n"), {});
    try {
      build_setup(s, 1, {});
      ADD_FAILURE() << "overlapping file grains were accepted: " << text;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(m.find("grains 0 and 1 overlap by") != std::string::npos ||
                  m.find("grain 0 overlaps wall 'wall0'") != std::string::npos)
          << m;
    }
  }
}

// Grains from a file start in the neighbour list's memory order whatever the file's order: a
// 12 x 12 x 3 lattice listed in random order ends up with each slab's rows one stretch of
// slots, every grain keeping its id (its line in the file) and its position.
TEST_F(GrainFileTest, FileGrainsStartInMemoryOrder) {
  std::vector<Vec3> x;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) x.emplace_back(0.0021 * i, 0.0021 * j, 0.0011 + 0.0021 * k);
  std::mt19937_64 rng(3);
  std::shuffle(x.begin(), x.end(), rng);
  std::string csv = "x,y,z,radius,density\n";
  for (const Vec3& p : x)
    csv += std::to_string(p.x()) + "," + std::to_string(p.y()) + "," + std::to_string(p.z()) +
           ",1e-3,2500\n";
  write("shuffled.csv", csv);
  Scenario s = load_scenario(scenario("file = \"shuffled.csv\"\nfile_material = \"glass\"\n"), {});
  const regolith::Setup setup = build_setup(s, 1, {});
  const Simulation& sim = *setup.sim;
  ASSERT_EQ(sim.grains.size(), x.size());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::int64_t id = sim.grains.id[k];
    ASSERT_TRUE(id >= 0 && id < std::int64_t(x.size()));
    EXPECT_LT((sim.grains.position[k] - x[std::size_t(id)]).norm(), 1e-9);  // 6 decimals
    moved += id != std::int64_t(k);
  }
  EXPECT_GT(moved, x.size() / 2);
  const NeighbourList& nl = sim.neighbours();
  ASSERT_GT(nl.slab_count(), 3u);
  ASSERT_EQ(nl.slab_rows.size(), x.size());
  for (std::size_t q = 0; q < x.size(); ++q) ASSERT_EQ(nl.slab_rows[q], q);
}

// Grains with awkward doubles everywhere: what is written reads back to the same bits, and a
// grain's mass, recomputed from the written density, is its mass to the last bit.
TEST_F(GrainFileTest, WrittenGrainsReadBackBitIdentical) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles p;
  const double densities[] = {2500, 2650, 1e3 * (2 + std::sqrt(2.0))};
  for (int i = 0; i < 50; ++i) {
    const double r = 1e-3 * (1 + 0.5 * u(rng)) / 3.0;
    p.add(100 + 3 * i, Vec3(u(rng), u(rng), 1 + u(rng)) / 7.0, Vec3(u(rng), u(rng), u(rng)) * M_PI,
          Vec3(u(rng), u(rng), u(rng)) / 3.0, r, densities[i % 3], std::uint16_t(i % 2));
  }
  const std::vector<std::string> names = {"glass", "steel"};
  for (const char* name : {"out.csv", "out.data"}) {
    const fs::path path = dir_ / name;
    write_grain_file(path, p, names);
    EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
    const GrainFile f = read_grain_file(path);
    ASSERT_EQ(f.grains.size(), p.size()) << name;
    const bool csv = f.format == GrainFile::Format::kCsv;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const FileGrain& g = f.grains[i];
      EXPECT_EQ(g.position, p.position[i]) << name << " " << i;
      EXPECT_EQ(g.velocity, p.velocity[i]) << name << " " << i;
      EXPECT_EQ(g.spin, p.spin[i]) << name << " " << i;
      EXPECT_EQ(g.radius, p.radius[i]) << name << " " << i;
      EXPECT_EQ(g.id, csv ? p.id[i] : p.id[i] + 1) << name << " " << i;
      if (csv)
        EXPECT_EQ(g.material, names[p.material[i]]);
      else
        EXPECT_EQ(g.type, p.material[i] + 1);
      // densities given as round numbers come back as written; every mass to the last bit
      if (i % 3 < 2) {
        EXPECT_EQ(g.density, densities[i % 3]) << name << " " << i;
      }
      EXPECT_EQ(sphere_mass(g.density, g.radius), p.mass[i]) << name << " " << i;
    }
  }
  // read by a scenario and written again: the same file
  write_grain_file(dir_ / "again.csv", p, names);
  const Scenario s = load_scenario(scenario("file = \"again.csv\"\n"), {});
  const Particles q = grain_masses(s);
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q.position[i], p.position[i]);
    EXPECT_EQ(q.radius[i], p.radius[i]);
    EXPECT_EQ(q.mass[i], p.mass[i]);
    EXPECT_EQ(q.material[i], p.material[i]);
  }
  Particles renumbered = p;
  for (std::size_t i = 0; i < p.size(); ++i) renumbered.id[i] = std::int64_t(i);
  write_grain_file(dir_ / "third.csv", q, names);
  write_grain_file(dir_ / "second.csv", renumbered, names);
  std::ifstream a(dir_ / "second.csv"), b(dir_ / "third.csv");
  const std::string ta((std::istreambuf_iterator<char>(a)), {}),
      tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ta, tb);
}

TEST_F(GrainFileTest, WriterRefusesUnknownExtensionAndMaterial) {
  Particles p;
  p.add(0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-3, 2500, 1);
  EXPECT_THROW(write_grain_file(dir_ / "out.xyz", p, {"a", "b"}), InputError);
  EXPECT_THROW(write_grain_file(dir_ / "out.csv", p, {"a"}), InputError);
  EXPECT_THROW(write_grain_file(dir_ / "out.csv", Particles{}, {"a"}), InputError);
}

}  // namespace
}  // namespace regolith
