// Triangle meshes: loading OBJ and STL (ASCII and binary) with welding, the checks that refuse
// bad surfaces (each message naming the file), and mass properties against analytic values —
// the unit cube, the n-gon prism the cylinder mesh really is, and the icosphere bracketed by the
// spheres inside and around it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "walls/mesh.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;

const fs::path kGeometry = fs::path(REGOLITH_SOURCE_DIR) / "geometry";

// |a - b| <= rel |b| for every element (b = 0 elements: |a| <= rel * scale).
void expect_relative(const Mat3& a, const Mat3& b, double rel) {
  const double scale = b.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a(i, j), b(i, j), rel * (b(i, j) != 0 ? std::abs(b(i, j)) : scale))
          << "element (" << i << ", " << j << ")";
}

std::size_t edge_count(const TriangleMesh& m) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return edges.size();
}

// STL writers of the test's own, independent of the loader: facets in the mesh's order.
void write_ascii_stl(const TriangleMesh& m, const fs::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "solid test\n");
  for (const auto& t : m.triangles) {
    std::fprintf(f, "facet normal 0 0 0\n outer loop\n");
    for (std::uint32_t v : t) {
      const Vec3& p = m.vertices[v];
      std::fprintf(f, "  vertex %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    }
    std::fprintf(f, " endloop\nendfacet\n");
  }
  std::fprintf(f, "endsolid test\n");
  std::fclose(f);
}

void write_binary_stl(const TriangleMesh& m, const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = "solid binary, header starting with solid";
  out.write(header, 80);
  const auto n = static_cast<std::uint32_t>(m.triangles.size());  // little-endian host (x86)
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : m.triangles) {
    float rec[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = static_cast<float>(m.vertices[t[c]][k]);
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    out.write("\0\0", 2);
  }
}

class MeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("regolith_test_mesh_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // `f` must throw InputError whose message names `file` and contains `fragment`.
  static void expect_refused(const std::function<void()>& f, const fs::path& file,
                             const std::string& fragment) {
    try {
      f();
      ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << "missing '" << fragment << "': " << what;
    }
  }
  fs::path dir_;
};

// The unit cube as OBJ text, 12 outward triangles; `skip` drops one, `flip` reverses one.
std::string cube_obj(int skip = -1, int flip = -1) {
  std::string s;
  for (int v = 0; v < 8; ++v)
    s += "v " + std::to_string((v & 1) - 0.5) + " " + std::to_string(((v >> 1) & 1) - 0.5) + " " +
         std::to_string(((v >> 2) & 1) - 0.5) + "\n";
  const int f[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6}, {1, 6, 5},
                        {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3}, {2, 4, 8}, {2, 8, 6}};
  for (int t = 0; t < 12; ++t) {
    if (t == skip) continue;
    const int b = t == flip ? 2 : 1, c = t == flip ? 1 : 2;
    s += "f " + std::to_string(f[t][0]) + " " + std::to_string(f[t][b]) + " " +
         std::to_string(f[t][c]) + "\n";
  }
  return s;
}

TEST_F(MeshTest, UnitCube) {
  const TriangleMesh m = load_mesh(kGeometry / "unit_cube.obj");
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(is_closed(m));
  const double density = 2700;  // kg/m^3
  const MassProperties p = mass_properties(m, density);
  EXPECT_NEAR(p.volume, 1.0, 1e-6);
  EXPECT_NEAR(p.mass, density, 1e-6 * density);
  EXPECT_LT(p.centre_of_mass.norm(), 1e-12);
  // solid cube of side s: I = m s^2 / 6 about every axis through the centre, no products
  expect_relative(p.inertia_about_com, density / 6.0 * Mat3::Identity(), 1e-6);
}

// The cylinder file is a regular 64-gon prism: compare with the prism's exact values, then see
// how far the prism is from the round cylinder.
TEST_F(MeshTest, CylinderIsTheExactPrism) {
  const TriangleMesh m = load_mesh(kGeometry / "cylinder_r0.5_h1_n64.stl");
  EXPECT_EQ(m.vertices.size(), 2u * 64 + 2);  // rims + cap centres, once welded
  EXPECT_EQ(m.triangles.size(), 4u * 64);
  EXPECT_TRUE(is_closed(m));
  const double n = 64, R = 0.5, h = 1.0, density = 1000, theta = 2 * kPi / n;
  // Regular n-gon of circumradius R: n triangles (centre, two rim points) of area R^2 sin(th)/2.
  // Polar second moment of a triangle (0, p1, p2): A/6 (|p1|^2 + |p2|^2 + p1.p2) = A R^2
  // (2 + cos th)/6; x and y share it equally (a regular polygon's second moment is isotropic).
  const double area = 0.5 * n * R * R * std::sin(theta);
  const double volume = area * h, mass = density * volume;
  const double izz = mass * R * R * (2 + std::cos(theta)) / 6;
  const double ixx = 0.5 * izz + mass * h * h / 12;
  const MassProperties p = mass_properties(m, density);
  // 1e-6: the file's coordinates are float32 (relative rounding 6e-8), the formulas exact.
  EXPECT_NEAR(p.volume, volume, 1e-6 * volume);
  EXPECT_NEAR(p.mass, mass, 1e-6 * mass);
  EXPECT_LT(p.centre_of_mass.norm(), 1e-7);
  expect_relative(p.inertia_about_com, Vec3(ixx, ixx, izz).asDiagonal().toDenseMatrix(), 1e-6);

  // Against the round cylinder the prism is short by 1 - sin(th)/th = 0.16% in volume and by
  // 0.32% in I_zz (one more factor (2 + cos th)/3 in R^2): within 0.2% and 0.4%.
  const double v_cyl = kPi * R * R * h, m_cyl = density * v_cyl;
  EXPECT_NEAR(p.volume / v_cyl, 1.0, 2e-3);
  EXPECT_NEAR(p.inertia_about_com(2, 2) / (0.5 * m_cyl * R * R), 1.0, 4e-3);
  EXPECT_NEAR(p.inertia_about_com(0, 0) / (m_cyl * (3 * R * R + h * h) / 12), 1.0, 4e-3);
}

// The icosphere is a polyhedron inscribed in the unit sphere: it lies between the ball of radius
// d_min (the nearest face plane) and the ball of radius R (the farthest vertex), so its volume
// is bracketed by theirs. Its inertia is isotropic (the mesh keeps the coordinate reflections
// and the cyclic permutation of axes of the icosahedron), so each diagonal element is
// 2/3 rho int r^2 dV; the missing shell of volume dV = V_ball - V lies between d_min and R, so
//   2/3 rho (4 pi R^5/5 - dV R^2) <= I <= 2/3 rho (4 pi R^5/5 - dV d_min^2).
TEST_F(MeshTest, IcosphereBetweenItsBalls) {
  const TriangleMesh m = load_mesh(kGeometry / "icosphere_r1_s3.stl");
  double r_max = 0, d_min = 1e300;
  for (const Vec3& v : m.vertices) r_max = std::max(r_max, v.norm());
  EXPECT_NEAR(r_max, 1.0, 1e-7);  // float32 coordinates
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    d_min = std::min(d_min, a.dot((b - a).cross(c - a).normalized()));
  }
  const double density = 3000;
  const MassProperties p = mass_properties(m, density);
  const double v_ball = 4.0 / 3.0 * kPi * std::pow(r_max, 3);
  EXPECT_GE(p.volume, 4.0 / 3.0 * kPi * std::pow(d_min, 3));
  EXPECT_LE(p.volume, v_ball);
  const double missing = v_ball - p.volume;  // m^3
  std::printf("icosphere: d_min = %.6f, volume %.6f = sphere x %.6f\n", d_min, p.volume,
              p.volume / v_ball);

  const Mat3& I = p.inertia_about_com;
  EXPECT_LT(p.centre_of_mass.norm(), 1e-9);
  const double i0 = I.trace() / 3;
  expect_relative(I, i0 * Mat3::Identity(), 1e-9);
  const double ball_r2 = 4 * kPi * std::pow(r_max, 5) / 5;  // m^5, int r^2 dV over the ball
  EXPECT_GE(i0, 2.0 / 3.0 * density * (ball_r2 - missing * r_max * r_max));
  EXPECT_LE(i0, 2.0 / 3.0 * density * (ball_r2 - missing * d_min * d_min));
  // Consistently with its own volume: 2/5 m R_eq^2, R_eq the radius of the ball of the same
  // volume. With eps = missing / V_ball and delta = 1 - d_min / R the bracket above puts the
  // ratio within (10/3) eps delta + eps^2 of 1 (first order cancels: the missing mass sits at
  // r ~ R).
  const double r_eq = std::cbrt(3 * p.volume / (4 * kPi));
  const double eps = missing / v_ball, delta = 1 - d_min / r_max;
  const double tolerance = 10.0 / 3.0 * eps * delta + eps * eps;
  std::printf("icosphere: I / (2/5 m R_eq^2) - 1 = %.2e (bound %.2e)\n",
              i0 / (0.4 * p.mass * r_eq * r_eq) - 1, tolerance);
  EXPECT_NEAR(i0 / (0.4 * p.mass * r_eq * r_eq), 1.0, tolerance);
}

TEST_F(MeshTest, TranslationMovesOnlyTheCentreOfMass) {
  const Vec3 shift(12.5, -7.25, 300.0);  // m
  for (const char* name : {"unit_cube.obj", "cylinder_r0.5_h1_n64.stl", "icosphere_r1_s3.stl"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = load_mesh(kGeometry / name);
    TriangleMesh moved = m;
    for (Vec3& v : moved.vertices) v += shift;
    const MassProperties a = mass_properties(m, 1500), b = mass_properties(moved, 1500);
    EXPECT_NEAR(b.volume, a.volume, 1e-9 * a.volume);
    EXPECT_LT((b.centre_of_mass - (a.centre_of_mass + shift)).norm(), 1e-9);
    expect_relative(b.inertia_about_com, a.inertia_about_com, 1e-9);
  }
}

// ASCII and binary STL of the same facets, and OBJ written back, give the same mesh, bit for bit.
TEST_F(MeshTest, AsciiBinaryAndObjAgree) {
  for (const char* name : {"icosphere_r1_s3.stl", "cylinder_r0.5_h1_n64.stl"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = load_mesh(kGeometry / name);
    write_ascii_stl(m, dir_ / "ascii.stl");
    write_binary_stl(m, dir_ / "binary.stl");
    write_obj(m, dir_ / "copy.obj");
    const MassProperties ref = mass_properties(m, 2000);
    for (const char* copy : {"ascii.stl", "binary.stl", "copy.obj"}) {
      SCOPED_TRACE(copy);
      const TriangleMesh c = load_mesh(dir_ / copy);
      EXPECT_EQ(c.vertices, m.vertices);
      EXPECT_EQ(c.triangles, m.triangles);
      const MassProperties p = mass_properties(c, 2000);
      EXPECT_EQ(p.volume, ref.volume);
      EXPECT_EQ(p.centre_of_mass, ref.centre_of_mass);
      EXPECT_EQ(p.inertia_about_com, ref.inertia_about_com);
    }
  }
}

// STL repeats every corner for every facet: welding must rebuild a closed sphere, V - E + F = 2.
TEST_F(MeshTest, WeldedStlIsASphere) {
  for (const char* name : {"icosphere_r1_s3.stl", "cylinder_r0.5_h1_n64.stl"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = load_mesh(kGeometry / name);
    EXPECT_TRUE(is_closed(m));
    EXPECT_EQ(boundary_edge_count(m), 0u);
    const long euler = long(m.vertices.size()) - long(edge_count(m)) + long(m.triangles.size());
    EXPECT_EQ(euler, 2);
  }
  const TriangleMesh s = load_mesh(kGeometry / "icosphere_r1_s3.stl");
  EXPECT_EQ(s.vertices.size(), 642u);
  EXPECT_EQ(s.triangles.size(), 1280u);
}

// Copies of a vertex within 1e-9 of the bounding-box diagonal are joined; farther ones are not.
TEST_F(MeshTest, WeldTolerance) {
  auto cube_with_copy = [&](double offset) {
    std::string s = cube_obj();
    char extra[96];
    std::snprintf(extra, sizeof extra, "v %.17g 0.5 0.5\n", 0.5 + offset);  // vertex 9 ~ vertex 8
    s.insert(0, extra);  // now vertex 1; the cube's vertices are 2..9
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
      // shift the face indices by one, and let the top faces use the copy instead of vertex 8
      if (s[i] == 'f') {
        std::size_t end = s.find('\n', i);
        std::string line = s.substr(i, end - i), shifted = "f";
        for (std::size_t k = 2; k < line.size();) {
          std::size_t sp = line.find(' ', k);
          if (sp == std::string::npos) sp = line.size();
          const int v = std::stoi(line.substr(k, sp - k));
          const bool top = line == "f 5 6 8" || line == "f 5 8 7";
          shifted += " " + std::to_string(v == 8 && top ? 1 : v + 1);
          k = sp + 1;
        }
        out += shifted + "\n";
        i = end;
      } else {
        out += s[i];
      }
    }
    return out;
  };
  const TriangleMesh near = load_mesh(write("near.obj", cube_with_copy(1e-10)));
  EXPECT_EQ(near.vertices.size(), 8u);
  EXPECT_TRUE(is_closed(near));
  EXPECT_NEAR(mass_properties(near, 1).volume, 1.0, 1e-9);
  const TriangleMesh far = load_mesh(write("far.obj", cube_with_copy(1e-6)));
  EXPECT_EQ(far.vertices.size(), 9u);
  EXPECT_FALSE(is_closed(far));
}

// Quads, `v/vt/vn` indices, negative (relative) indices, comments and ignored records, and a
// millimetre file read with scale = 1e-3.
TEST_F(MeshTest, ObjFeatures) {
  const std::string text =
      "# unit cube in mm, quads\nmtllib none.mtl\no cube\n"
      "v -500 -500 -500\nv 500 -500 -500\nv -500 500 -500\nv 500 500 -500\n"
      "vt 0 0\nvn 0 0 1\n"
      "v -500 -500 500\nv 500 -500 500\nv -500 500 500\nv 500 500 500   # last\n"
      "usemtl x\ns off\n"
      "f 1/1/1 3/1/1 4/1/1 2/1/1\n"
      "f -4//1 -3//1 -1//1 -2//1\n"  // 5 6 8 7
      "f 1 2 6 5\nf 3/1 7/1 8/1 4/1\nf 1 5 7 3\n"
      "f\t2 4 8 6\r\n";
  const TriangleMesh m = load_mesh(write("cube_mm.obj", text), 1e-3);
  EXPECT_EQ(m.triangles.size(), 12u);
  const MassProperties p = mass_properties(m, 1);
  EXPECT_NEAR(p.volume, 1.0, 1e-12);
  expect_relative(p.inertia_about_com, Mat3::Identity() / 6, 1e-12);
}

// Reversing every triangle leaves the solid the same; orient_outward undoes the reversal.
TEST_F(MeshTest, InwardMeshIsTheSameSolid) {
  const TriangleMesh m = load_mesh(kGeometry / "cylinder_r0.5_h1_n64.stl");
  TriangleMesh inward = m;
  for (auto& t : inward.triangles) std::swap(t[0], t[1]);
  const MassProperties a = mass_properties(m, 800), b = mass_properties(inward, 800);
  EXPECT_NEAR(b.volume, a.volume, 1e-14);
  EXPECT_LT((b.centre_of_mass - a.centre_of_mass).norm(), 1e-14);
  expect_relative(b.inertia_about_com, a.inertia_about_com, 1e-12);
  EXPECT_TRUE(orient_outward(inward));
  EXPECT_FALSE(orient_outward(inward));
  TriangleMesh outward = m;
  EXPECT_FALSE(orient_outward(outward));
  EXPECT_EQ(outward.triangles, m.triangles);
}

// The plate for contact tests: open, flat, +z normals, skinny triangles, busy vertices.
TEST_F(MeshTest, IrregularPlate) {
  const TriangleMesh m = load_mesh(kGeometry / "plate_irregular.obj");
  EXPECT_FALSE(is_closed(m));
  EXPECT_GT(boundary_edge_count(m), 4u);
  double area = 0, worst_aspect = 0;
  std::vector<int> valence(m.vertices.size(), 0);
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    EXPECT_GT(n.z(), 0);
    EXPECT_NEAR(n.x(), 0, 1e-15);
    EXPECT_NEAR(n.y(), 0, 1e-15);
    area += 0.5 * n.z();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    worst_aspect = std::max(worst_aspect, longest * longest / n.norm());  // longest / height
    for (std::uint32_t v : t) ++valence[v];
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_GT(worst_aspect, 50);
  EXPECT_GE(std::count_if(valence.begin(), valence.end(), [](int k) { return k >= 6; }), 3);
  EXPECT_EQ(long(m.vertices.size()) - long(edge_count(m)) + long(m.triangles.size()), 1);
}

TEST_F(MeshTest, OpenMeshHasNoMassProperties) {
  const fs::path file = write("open_cube.obj", cube_obj(/*skip=*/3));
  const TriangleMesh m = load_mesh(file);  // an open surface loads: a plate is one
  EXPECT_FALSE(is_closed(m));
  EXPECT_EQ(boundary_edge_count(m), 3u);
  expect_refused([&] { mass_properties(m, 1000); }, file, "is not closed: 3 boundary edges");
}

TEST_F(MeshTest, BadSurfacesAreRefused) {
  // a triangle whose corners are collinear
  fs::path f = write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 4\nf 1 2 3\n");
  expect_refused([&] { load_mesh(f); }, f, "triangle 1 (0-based; face on line 6) is degenerate");
  // three triangles on the edge (0,0,0)-(1,0,0)
  f = write("fin.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 2 3\nf 2 1 4\nf 2 1 5\n");
  expect_refused([&] { load_mesh(f); }, f, "is shared by 3 triangles");
  // one cube triangle wound the other way
  f = write("flipped.obj", cube_obj(-1, /*flip=*/7));
  expect_refused([&] { load_mesh(f); }, f, "in the same direction: inconsistent orientation");
  // the same facet twice
  f = write("duplicate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n");
  expect_refused([&] { load_mesh(f); }, f, "in the same direction");
}

TEST_F(MeshTest, BadFilesAreRefused) {
  fs::path f = dir_ / "missing.obj";
  expect_refused([&] { load_mesh(f); }, f, "cannot open");
  f = write("empty.stl", "");
  expect_refused([&] { load_mesh(f); }, f, "empty");
  f = write("mesh.ply", "ply\n");
  expect_refused([&] { load_mesh(f); }, f, "unknown mesh format");
  f = write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_refused([&] { load_mesh(f); }, f, "line 4: face index 9 is out of range");
  f = write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  expect_refused([&] { load_mesh(f); }, f, "index 0 is invalid");
  f = write("negative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n");
  expect_refused([&] { load_mesh(f); }, f, "reaches before the first vertex");
  f = write("novertex.obj", "v 0 0\n");
  expect_refused([&] { load_mesh(f); }, f, "line 1: a vertex needs three finite coordinates");
  f = write("noface.obj", "v 0 0 0\n");
  expect_refused([&] { load_mesh(f); }, f, "no faces");
  f = write("scale.obj", cube_obj());
  expect_refused([&] { load_mesh(f, -1.0); }, f, "scale");

  // a binary STL cut short (its header, as many, begins with "solid")
  std::ifstream in(kGeometry / "icosphere_r1_s3.stl", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t cut : {std::size_t(1), std::size_t(50), std::size_t(777)}) {
    f = write("truncated.stl", bytes.substr(0, bytes.size() - cut));
    expect_refused([&] { load_mesh(f); }, f, "declares 1280 facets");
  }
  f = write("short.stl", bytes.substr(0, 83));
  expect_refused([&] { load_mesh(f); }, f, "too short");
  // an ASCII STL cut inside a facet, and one with a four-vertex facet
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n";
  f = write("cut.stl", "solid x\n" + facet);
  expect_refused([&] { load_mesh(f); }, f, "ends inside the facet begun on line 2");
  f = write("quad.stl", "solid x\n" + facet + "vertex 1 1 0\nendloop\nendfacet\nendsolid x\n");
  expect_refused([&] { load_mesh(f); }, f, "line 7: a facet has more than three vertices");
  f = write("words.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n");
  expect_refused([&] { load_mesh(f); }, f, "line 4: a vertex needs three finite coordinates");
}

}  // namespace
}  // namespace regolith
