#include "io/scenario_reader.hpp"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "granular/contact_models/registry.hpp"
#include "io/data_dir.hpp"
#include "io/grain_file.hpp"
#include "io/toml_reader.hpp"
#include "io/toml_writer.hpp"
#include "walls/mesh_contact.hpp"
#include "walls/wall_groups.hpp"

namespace regolith {

namespace {

toml::table parse_text(std::string_view text, const std::filesystem::path& path) {
  try {
    return toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << "line " << e.source().begin.line << ", column " << e.source().begin.column << ": "
      << e.description();
    throw InputError(path.string(), "", "", "malformed TOML: " + m.str());
  }
}

// Where find_file and find_asset looked, for messages.
std::string where_looked() {
  std::string dirs;
  for (const std::filesystem::path& d : data_dirs())
    dirs += (dirs.empty() ? "" : ", ") + d.string();
  if (dirs.empty())
    return "looked beside the scenario and one folder up; found no data folder of regolith: set "
           "REGOLITH_DATA_DIR to its share/regolith";
  return "looked beside the scenario, one folder up, and in " + dirs;
}

std::string read_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), "", "", "is a folder, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

toml::table parse_file(const std::filesystem::path& path) {
  return parse_text(read_text(path), path);
}

// A name that labels output (a file stem, an HDF5 group or dataset, a CSV column): not empty,
// no '/' (a path separator in a file name and an HDF5 path) or ':' (the XDMF file's separator
// of file and dataset), and not "." or "..".
void require_output_name(const TableReader& t, const std::string& key, const std::string& name) {
  t.require(
      !name.empty() && name.find_first_of("/:") == std::string::npos && name != "." && name != "..",
      key,
      "names output files, HDF5 groups and CSV columns: must be non-empty and hold no '/' "
      "or ':'");
}

// The name of a probe that writes /summary/NAME (touchdown, bounce): an output name, unique among
// those probes.
std::string read_summary_probe_name(TableReader& p, const Scenario& s, const char* fallback) {
  const std::string name = p.string("name", fallback);
  require_output_name(p, "name", name);
  for (const ProbeSpec& other : s.probes)
    p.require((other.type != "touchdown" && other.type != "bounce") || other.name != name, "name",
              "another probe has the name '" + name + "' (it names /summary/NAME)");
  return name;
}

// The dynamic body that `key` names, as an index into s.bodies.
int read_dynamic_body(TableReader& p, const Scenario& s, const char* key) {
  const std::string name = p.string(key);
  int found = -1;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == name) found = int(b);
  p.require(found >= 0, key, "no dynamic [[bodies]] entry has this name");
  return found;
}

// A [[probes]] entry of type "touchdown" (sim/touchdown.hpp): a head on a hysteretic-spring
// arm under a spacecraft, both dynamic bodies, the joint between them.
ProbeSpec read_touchdown_probe(TableReader& p, const Scenario& s) {
  ProbeSpec ps;
  ps.type = "touchdown";
  ps.name = read_summary_probe_name(p, s, "touchdown");
  const int head = read_dynamic_body(p, s, "head"),
            spacecraft = read_dynamic_body(p, s, "spacecraft");
  p.require(head != spacecraft, "spacecraft", "must be another body than the head");
  ps.head = s.bodies[head].name;
  ps.spacecraft = s.bodies[spacecraft].name;
  ps.joint = p.string("joint");
  const JointSpec* joint = nullptr;
  for (const JointSpec& j : s.joints)
    if (j.name == ps.joint) joint = &j;
  p.require(joint != nullptr, "joint", "no [[joints]] entry has this name");
  p.require(joint->kind == JointKind::kPrismatic && joint->law_kind == AxialLawKind::kHysteretic,
            "joint",
            "must be a prismatic joint with a hysteretic spring (force.law = \"hysteretic\")");
  p.require((joint->body_a == spacecraft && joint->body_b == head) ||
                (joint->body_a == head && joint->body_b == spacecraft),
            "joint", "must join the head and the spacecraft");
  ps.speed_time = p.number("speed_time", ps.speed_time);
  p.require(ps.speed_time >= 0, "speed_time", "must be >= 0 (s)");
  ps.column_radius = p.number("column_radius", 0.0);
  p.require(ps.column_radius >= 0, "column_radius",
            "must be >= 0 (m); 0 = the head's walls' largest extent");
  p.finish();
  return ps;
}

// A [[probes]] entry of type "bounce" (sim/bounce.hpp): the contact phases of a dynamic body.
ProbeSpec read_bounce_probe(TableReader& p, const Scenario& s) {
  ProbeSpec ps;
  ps.type = "bounce";
  ps.name = read_summary_probe_name(p, s, "bounce");
  ps.body = s.bodies[std::size_t(read_dynamic_body(p, s, "body"))].name;
  ps.quiet_time = p.number("quiet_time", ps.quiet_time);
  p.require(ps.quiet_time > 0, "quiet_time", "must be > 0 (s)");
  ps.column_radius = p.number("column_radius", 0.0);
  p.require(ps.column_radius >= 0, "column_radius",
            "must be >= 0 (m); 0 = the body's walls' largest extent");
  if (p.has("normal")) {
    ps.normal = p.vec3("normal");
    p.require(ps.normal.norm() > 0, "normal", "must not be zero");
    ps.normal.normalize();
  }
  p.finish();
  return ps;
}

std::vector<std::string> material_names(const Scenario& s) {
  std::vector<std::string> names;
  for (const auto& [k, v] : s.material_index) names.push_back(k);
  return names;
}

// The sub-models of a [contact] or [[contact.pair]] table, by name, stage by stage; a stage
// not named keeps its sub-model from `fallback`.
ContactModelChoice read_models(TableReader& t, const ContactModelChoice& fallback) {
  ContactModelChoice c = fallback;
  auto model = [&](const char* stage, int current) {
    if (!t.has(stage)) return current;
    const std::string name = t.string(stage);
    const int v = find_sub_model(stage, name);
    if (v < 0) {
      std::vector<std::string> known;
      for (const SubModelInfo& m : registered_sub_models())
        if (m.stage == stage) known.emplace_back(m.name);
      t.require(false, stage,
                "unknown " + std::string(stage) + " model (known: " + sub_model_names(stage) + ")" +
                    did_you_mean(name, known));
    }
    return v;
  };
  c.normal = NormalModel(model("normal", int(c.normal)));
  c.tangential = TangentialModel(model("tangential", int(c.tangential)));
  c.rolling = RollingModel(model("rolling", int(c.rolling)));
  c.twisting = TwistingModel(model("twisting", int(c.twisting)));
  c.cohesion = CohesionModel(model("cohesion", int(c.cohesion)));
  return c;
}

// The enum value of a stage's sub-model in `c`.
int model_value(const ContactModelChoice& c, std::string_view stage) {
  if (stage == "normal") return int(c.normal);
  if (stage == "tangential") return int(c.tangential);
  if (stage == "rolling") return int(c.rolling);
  if (stage == "twisting") return int(c.twisting);
  return int(c.cohesion);
}

// "must lie in (0, 1]", "must be >= 0", "must be > 0 (Pa)": the bounds of a parameter in words.
std::string bounds_text(const ParamSpec& p) {
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const std::string unit = p.unit == "1" ? "" : " (" + std::string(p.unit) + ")";
  if (p.upper < kNoUpperBound)
    return "must lie in " + std::string(p.lower_inclusive ? "[" : "(") + num(p.lower) + ", " +
           num(p.upper) + "]" + unit;
  return std::string(p.lower_inclusive ? "must be >= " : "must be > ") + num(p.lower) + unit;
}

// The density, then every material parameter a registered contact sub-model declares
// (granular/contact_models/registry.hpp), each checked against its bounds when given.
void read_material_fields(TableReader& t, Material& m) {
  m.density = t.number("density", m.density);
  t.require(m.density > 0, "density", "must be > 0 (kg/m^3)");
  for (const ParamSpec& p : all_material_params()) {
    const std::string key(p.key);
    const bool given = t.has(key);
    m.*p.field = t.number(key, m.*p.field);
    if (!given && key == "youngs_modulus" && m.*p.field == 0) {
      t.forget(key);  // 0: not given (checked where it is needed)
      continue;
    }
    const double v = m.*p.field;
    t.require((p.lower_inclusive ? v >= p.lower : v > p.lower) && v <= p.upper, key,
              bounds_text(p));
  }
}

Material read_material(TableReader t, const std::string& name,
                       const std::filesystem::path& scenario_dir) {
  Material m;
  m.name = name;
  if (t.has("preset")) {
    const std::string preset = t.string("preset");
    const auto file =
        find_asset(std::filesystem::path("materials") / (preset + ".toml"), scenario_dir);
    if (file.empty()) {
      std::vector<std::string> known;
      std::error_code ec;
      const auto dir = find_asset("materials", scenario_dir);
      if (!dir.empty())
        for (const auto& e : std::filesystem::directory_iterator(dir, ec))
          if (e.path().extension() == ".toml") known.push_back(e.path().stem().string());
      throw InputError(t.file(), t.full("preset"), preset,
                       "no such preset in assets/materials (" + where_looked() +
                           "; presets: glass_beads, moderate, gravel, dry_sand, aluminium, "
                           "steel, nylon, ...)" +
                           did_you_mean(preset, known));
    }
    const toml::table pt = parse_file(file);
    TableReader pr(pt, "", file.string());
    pr.string("description", "");
    read_material_fields(pr, m);
    pr.finish();
  }
  read_material_fields(t, m);  // (writes the preset's values into the resolved scenario)
  t.finish();
  t.erase("preset");
  return m;
}

std::uint16_t material_ref(TableReader& t, const std::string& key, const Scenario& s) {
  const std::string name = t.string(key);
  auto it = s.material_index.find(name);
  if (it == s.material_index.end()) {
    std::string known;
    for (const auto& [k, v] : s.material_index) known += (known.empty() ? "" : ", ") + k;
    throw InputError(
        t.file(), t.full(key), "\"" + name + "\"",
        "unknown material (defined: " + known + ")" + did_you_mean(name, material_names(s)));
  }
  return it->second;
}

Vec3 unit(TableReader& t, const std::string& key, const Vec3& fallback) {
  const Vec3 v = t.vec3(key, fallback);
  t.require(v.norm() > 0, key, "must be a non-zero vector");
  return v.normalized();
}

// Orthonormal frame with e3 = axis; e1 along `hint` projected, or any perpendicular.
Mat3 frame_from_axis(const Vec3& axis, const Vec3& hint) {
  Vec3 e1 = hint - hint.dot(axis) * axis;
  if (e1.norm() < 1e-9) {
    e1 = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    e1 -= e1.dot(axis) * axis;
  }
  e1.normalize();
  Mat3 f;
  f.col(0) = e1;
  f.col(1) = axis.cross(e1);
  f.col(2) = axis;
  return f;
}

WallSide read_side(TableReader& t) {
  const std::string s = t.string("side", "both");
  if (s == "both") return WallSide::kBoth;
  if (s == "inner") return WallSide::kInner;
  if (s == "outer") return WallSide::kOuter;
  t.require(false, "side", "must be \"both\", \"inner\" or \"outer\"");
  return WallSide::kBoth;
}

WallMotion read_motion(TableReader t) {
  WallMotion m;
  const std::string type = t.string("type", "fixed");
  if (type == "fixed") {
    m.kind = MotionKind::kFixed;
  } else if (type == "constant_velocity") {
    m.kind = MotionKind::kConstantVelocity;
    m.velocity = t.vec3("velocity");
  } else if (type == "oscillation") {
    m.kind = MotionKind::kOscillation;
    m.direction = unit(t, "direction", Vec3::UnitZ());
    m.amplitude = t.number("amplitude");
    t.require(m.amplitude >= 0, "amplitude", "must be >= 0 (m)");
    if (t.has("frequency")) {
      const double f = t.number("frequency");
      t.require(f > 0, "frequency", "must be > 0 (Hz)");
      m.angular_frequency = 2 * kPi * f;
    } else {
      m.angular_frequency = t.number("angular_frequency");
      t.require(m.angular_frequency > 0, "angular_frequency", "must be > 0 (rad/s)");
    }
    m.phase = t.number("phase", 0.0);
  } else if (type == "rotation") {
    m.kind = MotionKind::kRotation;
    m.axis = unit(t, "axis", Vec3::UnitZ());
    m.axis_point = t.vec3("axis_point", Vec3::Zero());
    m.angular_velocity = t.number("angular_velocity");
  } else {
    t.require(false, "type",
              "must be \"fixed\", \"constant_velocity\", \"oscillation\" or \"rotation\"");
  }
  t.finish();
  return m;
}

// A file named in a scenario: as given if absolute, else beside the scenario, one folder up
// (scenarios/ next to geometry/), or in regolith's data folders (data_dirs(): an installed
// share/regolith/ holds geometry/).
std::filesystem::path find_file(const std::string& name, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path p(name);
  if (p.is_absolute()) return p;
  std::error_code ec;  // (a name too long for the file system is not there: no exception)
  for (const fs::path& c : {dir / p, dir / ".." / p})
    if (fs::exists(c, ec)) return c;
  for (const fs::path& d : data_dirs())
    if (fs::exists(d / p, ec)) return d / p;
  return {};
}

// A path as the resolved scenario writes it: absolute, so that it runs from any folder.
std::string absolute_path(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(p, ec);
  return (ec ? p : a).lexically_normal().string();
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

// grains.file: grains from a CSV or LAMMPS data file (found as mesh files are), each with a
// material from the CSV's material column, from grains.file_types by LAMMPS atom type, or
// grains.file_material for all of them.
void read_file_grains(TableReader& g, Scenario& s, const std::filesystem::path& dir) {
  const std::string name = g.string("file");
  const std::filesystem::path path = find_file(name, dir);
  if (path.empty())
    throw InputError(g.file(), g.full("file"), quoted(name),
                     "no such grain file (" + where_looked() + ")");
  GrainFile f;
  try {
    f = read_grain_file(path);
  } catch (const InputError& e) {
    throw InputError(g.file(), g.full("file"), quoted(name), e.what());
  }
  auto bad_grain = [&](const FileGrain& fg, const std::string& what) {
    throw InputError(g.file(), g.full("file"), quoted(name),
                     path.string() + ": line " + std::to_string(fg.line) + ": " + what);
  };
  auto lookup = [&](const std::string& material) -> int {
    auto it = s.material_index.find(material);
    return it == s.material_index.end() ? -1 : int(it->second);
  };
  std::string known;
  for (const auto& [k, v] : s.material_index) known += (known.empty() ? "" : ", ") + k;

  const bool csv = f.format == GrainFile::Format::kCsv;
  const bool one = g.has("file_material"), by_type = g.has("file_types");
  g.require(!(one && by_type), "file_types",
            "give grains.file_material (one material for every grain) or grains.file_types (one "
            "per LAMMPS atom type), not both");
  std::uint16_t material = 0;
  if (one) material = material_ref(g, "file_material", s);
  std::vector<std::uint16_t> types;
  if (by_type) {
    g.require(!csv, "file_types",
              "maps LAMMPS atom types to materials; a CSV file names its materials in a "
              "\"material\" column, or takes grains.file_material");
    for (const std::string& m : g.strings("file_types")) {
      const int k = lookup(m);
      g.require(k >= 0, "file_types",
                "names an unknown material \"" + m + "\" (defined: " + known + ")");
      types.push_back(std::uint16_t(k));
    }
    g.require(!types.empty(), "file_types", "must name at least one material");
  }
  if (csv && f.has_material_column)
    g.require(!one, "file_material",
              "the file has a \"material\" column, which names each grain's material");
  else if (!one && !by_type)
    g.require(false, "file",
              csv ? "the file has no \"material\" column: give grains.file_material = \"NAME\""
                  : "give grains.file_material = \"NAME\" (every grain) or grains.file_types = "
                    "[\"NAME\", ...] (atom type 1, 2, ...)");
  s.grains_file = name;
  g.set("file", absolute_path(path));  // (after the checks, whose messages name it as given)
  for (const FileGrain& fg : f.grains) {
    GrainSpec gs;
    gs.position = fg.position;
    gs.velocity = fg.velocity;
    gs.spin = fg.spin;
    gs.radius = fg.radius;
    gs.density = fg.density;
    gs.material = material;
    if (csv && f.has_material_column) {
      const int k = lookup(fg.material);
      if (k < 0) bad_grain(fg, "unknown material \"" + fg.material + "\" (defined: " + known + ")");
      gs.material = std::uint16_t(k);
    } else if (by_type) {
      if (std::size_t(fg.type) > types.size())
        bad_grain(fg, "atom type " + std::to_string(fg.type) + ", but grains.file_types names " +
                          std::to_string(types.size()) + " type(s)");
      gs.material = types[std::size_t(fg.type) - 1];
    }
    s.file_grains.push_back(gs);
  }
}

Mat3 read_rotation(TableReader& t) {
  const Vec3 axis = unit(t, "rotation_axis", Vec3::UnitZ());
  const double angle = t.number("rotation_angle", 0.0);
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// `group_names`: the [[walls]] group names seen so far, indexed by Wall::group.
Wall read_wall(TableReader t, const Scenario& s, std::size_t index,
               const std::filesystem::path& dir, std::vector<std::string>& group_names) {
  Wall w;
  w.name = t.string("name", "wall" + std::to_string(index));
  require_output_name(t, "name", w.name);
  const std::string type = t.string("type");
  w.material = material_ref(t, "material", s);
  auto positive = [&](const char* k) {
    const double v = t.number(k);
    t.require(v > 0, k, "must be > 0 (m)");
    return v;
  };
  if (type == "plane") {
    w.shape = WallShape::kPlane;
    w.origin0 = t.vec3("point");
    w.frame0 = frame_from_axis(unit(t, "normal", Vec3::UnitZ()), Vec3::UnitX());
  } else if (type == "rectangle") {
    w.shape = WallShape::kRectangle;
    w.origin0 = t.vec3("center");
    w.frame0 = frame_from_axis(unit(t, "normal", Vec3::UnitZ()), t.vec3("u_axis", Vec3::UnitX()));
    const std::vector<double> h = t.numbers("half_size");
    t.require(h.size() == 2 && h[0] > 0 && h[1] > 0, "half_size",
              "must be [a, b] with a, b > 0 (m)");
    w.half_length_1 = h[0];
    w.half_length_2 = h[1];
  } else if (type == "disk") {
    w.shape = WallShape::kAxisymmetric;
    w.origin0 = t.vec3("center");
    w.frame0 = frame_from_axis(unit(t, "normal", Vec3::UnitZ()), Vec3::UnitX());
    w.rho1 = positive("radius");
    w.rho0 = t.number("inner_radius", 0.0);
    t.require(w.rho0 >= 0 && w.rho0 < w.rho1, "inner_radius", "must lie in [0, radius)");
  } else if (type == "cylinder" || type == "cone") {
    w.shape = WallShape::kAxisymmetric;
    w.origin0 = t.vec3("base_center");
    w.frame0 = frame_from_axis(unit(t, "axis", Vec3::UnitZ()), Vec3::UnitX());
    w.rho0 = positive("radius");
    w.rho1 = type == "cone" ? t.number("radius_top") : t.number("radius_top", w.rho0);
    t.require(w.rho1 >= 0, "radius_top", "must be >= 0 (m)");
    w.z1 = positive("height");
    w.side = read_side(t);
  } else if (type == "shell") {
    w.shape = WallShape::kSphereShell;
    w.origin0 = t.vec3("center");
    w.shell_radius = positive("radius");
    w.side = read_side(t);
  } else if (type == "mesh") {
    w.shape = WallShape::kMesh;
    const std::string name = t.string("file");
    const std::filesystem::path path = find_file(name, dir);
    if (path.empty())
      throw InputError(t.file(), t.full("file"), "\"" + name + "\"",
                       "no such mesh file (" + where_looked() + ")");
    t.set("file", absolute_path(path));
    const double scale = t.number("scale", 1.0);
    t.require(scale > 0, "scale", "must be > 0 (metres per file unit)");
    const std::string side = t.string("side", "auto");
    t.require(side == "auto" || side == "outer" || side == "inner" || side == "both", "side",
              "must be \"auto\", \"outer\", \"inner\" or \"both\"");
    TriangleMesh loaded;
    try {
      loaded = load_mesh(path, scale);
    } catch (const InputError& e) {
      throw InputError(t.file(), t.full("file"), "\"" + name + "\"", e.what());
    }
    const bool closed = is_closed(loaded);
    t.require(closed || side == "auto" || side == "both", "side",
              "only a closed mesh has an inside and an outside; this one has " +
                  std::to_string(boundary_edge_count(loaded)) + " boundary edges");
    if (closed) orient_outward(loaded);  // an inward-wound file: outside is outside
    w.mesh = build_mesh_geometry(std::move(loaded), side == "outer"   ? 1
                                                    : side == "inner" ? -1
                                                    : side == "both"  ? 0
                                                                      : 2);
    // the file's coordinates are in the wall frame: rotated, then moved to `position`
    w.origin0 = t.vec3("position", Vec3::Zero());
    w.frame0 = read_rotation(t);
  } else {
    t.require(false, "type",
              "must be one of \"plane\", \"rectangle\", \"disk\", \"cylinder\", \"cone\", "
              "\"shell\", \"mesh\"");
  }
  if (t.has("body")) {
    t.require(w.shape != WallShape::kPlane, "body",
              "an infinite plane cannot belong to a body; use a rectangle or a disk");
    const std::string b = t.string("body");
    int found = -1;
    for (std::size_t k = 0; k < s.body_names.size(); ++k)
      if (s.body_names[k] == b) found = int(k);
    t.require(found >= 0, "body", "no [[bodies]] entry has this name");
    t.require(!t.has_table("motion"), "motion",
              "a wall of a body moves with the body; give the motion to the body");
    w.body = found;
  }
  if (t.has("group")) {
    const std::string g = t.string("group");
    t.require(!g.empty(), "group", "must name the surface the wall is part of");
    t.require(w.shape != WallShape::kMesh, "group",
              "a mesh is one surface by itself (its triangles' features are merged already)");
    t.require(w.body < 0, "group",
              "the walls of a body form one surface already; a group is for walls of "
              "prescribed motion");
    const auto it = std::find(group_names.begin(), group_names.end(), g);
    w.group = int(it - group_names.begin());
    if (it == group_names.end()) group_names.push_back(g);
  }
  if (t.has_table("motion")) w.motion = read_motion(t.table("motion"));
  if (w.shape == WallShape::kPlane && w.motion.kind == MotionKind::kRotation)
    t.require(false, "motion", "an infinite plane cannot rotate; use a rectangle");
  // a rigid floor or slope for bodies (sim/floor_contact.hpp)
  w.body_contact = t.boolean("body_contact", false);
  if (w.body_contact) {
    t.require(w.shape == WallShape::kPlane, "body_contact",
              "only a plane stops bodies (their closed meshes' vertices against it)");
    t.require(w.motion.kind == MotionKind::kFixed, "body_contact",
              "a plane that stops bodies must be fixed (no [walls.motion])");
    // (absent: "auto", not written into the resolved scenario, whose k_n = "auto" is the contact's)
    if (t.has("body_k_n") && t.number_or_auto("body_k_n", w.body_k_n))
      t.require(w.body_k_n > 0, "body_k_n", "must be > 0 (N/m) or \"auto\"");
  } else {
    t.require(!t.has("body_k_n"), "body_k_n", "is for a plane with body_contact = true");
  }
  t.finish();
  return w;
}

SizeDistribution read_size(TableReader t) {
  SizeDistribution d;
  const std::string type = t.string("type");
  auto radius = [&](const char* k) {
    const double v = t.number(k);
    t.require(v > 0, k, "must be > 0 (m)");
    return v;
  };
  if (type == "mono") {
    d.kind = SizeDistribution::Kind::kMono;
    d.radius = radius("radius");
  } else if (type == "uniform" || type == "power_law") {
    d.kind =
        type == "uniform" ? SizeDistribution::Kind::kUniform : SizeDistribution::Kind::kPowerLaw;
    d.r_min = radius("r_min");
    d.r_max = radius("r_max");
    t.require(d.r_max >= d.r_min, "r_max", "must be >= r_min");
    if (type == "power_law") d.index = t.number("index", d.index);
  } else if (type == "normal") {
    d.kind = SizeDistribution::Kind::kNormal;
    d.mean = radius("mean");
    d.sigma = t.number("sigma");
    t.require(d.sigma > 0, "sigma", "must be > 0 (m); for one size use type = \"mono\"");
    d.cutoff_sigmas = t.number("cutoff_sigmas", 1.0);
    t.require(d.cutoff_sigmas > 0, "cutoff_sigmas", "must be > 0");
    t.require(d.mean - d.cutoff_sigmas * d.sigma > 0, "sigma",
              "mean - cutoff_sigmas * sigma must stay > 0: radii would be negative");
  } else {
    t.require(false, "type", "must be \"mono\", \"uniform\", \"normal\" or \"power_law\"");
  }
  t.finish();
  return d;
}

BedRegion read_region(TableReader t) {
  BedRegion r;
  const std::string lattice = t.string("lattice", "cubic");
  t.require(lattice == "cubic" || lattice == "fcc" || lattice == "random", "lattice",
            "must be \"cubic\", \"fcc\" or \"random\"");
  r.lattice = lattice == "fcc"      ? BedRegion::Lattice::kFcc
              : lattice == "random" ? BedRegion::Lattice::kRandom
                                    : BedRegion::Lattice::kCubic;
  const std::string type = t.string("type");
  if (type == "box") {
    r.kind = BedRegion::Kind::kBox;
    r.lo = t.vec3("lo");
    r.hi = t.vec3("hi");
    t.require((r.hi - r.lo).minCoeff() > 0, "hi", "must exceed lo in x, y and z");
  } else if (type == "cylinder") {
    r.kind = BedRegion::Kind::kCylinder;
    r.base_center = t.vec3("base_center");
    r.radius = t.number("radius");
    r.height = t.number("height");
    t.require(r.radius > 0, "radius", "must be > 0 (m)");
    t.require(r.height > 0, "height", "must be > 0 (m)");
  } else {
    t.require(false, "type", "must be \"box\" or \"cylinder\" (axis along z)");
  }
  t.finish();
  return r;
}

// A body preset (assets/bodies/NAME.toml) as a [[bodies]] entry names it: the preset file, the
// wall tables of the shape chosen (in the preset's frame), and where the frame's origin goes.
struct BodyPreset {
  std::filesystem::path file;
  std::shared_ptr<const toml::table> root;  // the parsed preset file
  std::string walls_key;                    // "walls" or "shapes.NAME.walls", for messages
  const toml::array* walls = nullptr;       // into *root
  std::string material;                     // the scenario material of every preset wall
  Vec3 position = Vec3::Zero();             // m, world position of the preset frame's origin
  Mat3 rotation = Mat3::Identity();         // world from preset frame (attitude or rotation_*)
};

// A [[bodies]] entry as read before the walls: its mass properties from meshes come later.
struct PendingBody {
  bool kinematic = false;
  WallMotion motion;
  BodySpec spec;
  double density = 0;  // kg/m^3: mass properties from the body's closed meshes
  double clearance = std::numeric_limits<double>::quiet_NaN();  // m, above the settled bed
  std::string prefix;                                           // "bodies.N", for messages
  std::optional<BodyPreset> preset;
};

void check_inertia(TableReader& t, const Mat3& inertia, const std::string& key) {
  // principal moments positive and obeying the triangle inequality I1 + I2 >= I3
  Eigen::SelfAdjointEigenSolver<Mat3> es(inertia);
  const Vec3 m = es.eigenvalues();
  t.require(m.minCoeff() > 0, key, "principal moments must be > 0 (kg m^2)");
  t.require(m[0] + m[1] >= m[2] * (1 - 1e-9), key,
            "no rigid body has these moments: the two smaller must sum to at least the "
            "largest");
}

// mass, centre_of_mass and inertia (or principal_moments) of a [[bodies]] entry or a body preset;
// with `all` each is required, else only those given are read (a scenario overriding a preset's).
void read_mass_properties(TableReader& b, BodySpec& bs, bool all) {
  if (all || b.has("mass")) {
    bs.mass = b.number("mass");
    b.require(bs.mass > 0, "mass", "must be > 0 (kg)");
  }
  if (all || b.has("centre_of_mass")) bs.com = b.vec3("centre_of_mass");
  if (b.has("principal_moments")) {
    const Vec3 m = b.vec3("principal_moments");
    bs.inertia = m.asDiagonal();
    b.require(!b.has("inertia"), "inertia", "give inertia or principal_moments, not both");
    check_inertia(b, bs.inertia, "principal_moments");
  } else if (all || b.has("inertia")) {
    const std::vector<double> v = b.numbers("inertia");
    b.require(v.size() == 9 || v.size() == 3, "inertia",
              "must be [Ixx, Iyy, Izz] or the 9 entries of the tensor, row by row (kg m^2)");
    if (v.size() == 3) {
      bs.inertia = Vec3(v[0], v[1], v[2]).asDiagonal();
    } else {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) bs.inertia(r, c) = v[3 * r + c];
      b.require((bs.inertia - bs.inertia.transpose()).norm() <= 1e-12 * bs.inertia.norm(),
                "inertia", "must be symmetric");
    }
    check_inertia(b, bs.inertia, "inertia");
  }
}

// The rotation of a preset body (world from preset frame): `attitude = "NAME"`, one of the
// preset's [attitudes.NAME] rotations (given for motion along +x), turned about z so that +x
// goes along the horizontal part of the body's initial velocity (along +x if it has none); or
// `rotation_axis` and `rotation_angle` (rad) as a mesh wall's; or none.
Mat3 read_preset_rotation(TableReader& b, TableReader& preset,
                          const std::vector<std::string>& attitudes, const std::string& name,
                          const std::filesystem::path& file, const Vec3& velocity) {
  const bool rotated = b.has("rotation_axis") || b.has("rotation_angle");
  if (!b.has("attitude")) return rotated ? read_rotation(b) : Mat3::Identity().eval();
  b.require(!rotated, "attitude", "give attitude or rotation_axis and rotation_angle, not both");
  const std::string a = b.string("attitude");
  if (std::find(attitudes.begin(), attitudes.end(), a) == attitudes.end()) {
    std::string list;
    for (const std::string& k : attitudes) list += (list.empty() ? "" : ", ") + k;
    b.require(false, "attitude",
              "the preset \"" + name + "\" (" + file.string() + ") has no such attitude (" +
                  (list.empty() ? std::string("it names none") : "attitudes: " + list) + ")" +
                  did_you_mean(a, attitudes));
  }
  TableReader one = preset.table("attitudes").table(a);
  const Mat3 r = read_rotation(one);
  const double heading = std::hypot(velocity.x(), velocity.y()) > 0
                             ? std::atan2(velocity.y(), velocity.x())
                             : 0.0;  // rad, of the motion about z
  return Eigen::AngleAxisd(heading, Vec3::UnitZ()).toRotationMatrix() * r;
}

// `preset = "NAME"` of a [[bodies]] entry: assets/bodies/NAME.toml (found as material presets
// are), its mass properties into `pb.spec` (in the preset's frame, moved to `position`, each one
// the scenario gives overriding the preset's) and its walls of `shape` kept for after the
// scenario's walls.
void read_body_preset(TableReader& b, PendingBody& pb, const Scenario& s,
                      const std::filesystem::path& scenario_dir) {
  namespace fs = std::filesystem;
  const std::string name = b.string("preset");
  const fs::path file = find_asset(fs::path("bodies") / (name + ".toml"), scenario_dir);
  if (file.empty()) {
    std::vector<std::string> known;
    std::string list;
    std::error_code ec;
    if (const fs::path dir = find_asset("bodies", scenario_dir); !dir.empty())
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".toml") known.push_back(e.path().stem().string());
    std::sort(known.begin(), known.end());
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError(b.file(), b.full("preset"), quoted(name),
                     "no such body preset in assets/bodies (" + where_looked() + "; presets: " +
                         (list.empty() ? "none found" : list) + ")" + did_you_mean(name, known));
  }
  BodyPreset p;
  p.file = file;
  p.root = std::make_shared<const toml::table>(parse_file(file));
  TableReader pr(*p.root, "", file.string());
  pr.string("description", "");
  read_mass_properties(pr, pb.spec, true);  // the preset's, read (and checked) for a kinematic
                                            // body too
  // the wall set: [[walls]] (the preset's one shape), or one of [shapes.NAME] ([[...walls]])
  std::vector<std::string> shapes;
  if (pr.has_table("shapes")) {
    pr.require(!pr.has("walls"), "walls",
               "give the walls in [shapes.NAME] tables or as [[walls]], not both");
    TableReader st = pr.table("shapes");
    shapes = st.keys();
    const std::string fallback = pr.string("default_shape");
    pr.require(std::find(shapes.begin(), shapes.end(), fallback) != shapes.end(), "default_shape",
               "names no [shapes.NAME] table of the preset");
    const std::string shape = b.string("shape", fallback);
    if (std::find(shapes.begin(), shapes.end(), shape) == shapes.end()) {
      std::string list;
      for (const std::string& k : shapes) list += (list.empty() ? "" : ", ") + k;
      b.require(false, "shape",
                "the preset \"" + name + "\" (" + file.string() +
                    ") has no such shape (shapes: " + list + ")" + did_you_mean(shape, shapes));
    }
    for (const std::string& k : shapes) {
      TableReader one = st.table(k);
      one.tables("walls");  // (each read later, by read_wall)
      one.string("description", "");
      one.finish();
    }
    st.finish();
    p.walls_key = "shapes." + shape + ".walls";
    p.walls = (*p.root)["shapes"][shape]["walls"].as_array();
  } else {
    b.require(!b.has("shape"), "shape",
              "the preset \"" + name + "\" (" + file.string() + ") has one wall set, no shapes");
    pr.tables("walls");
    p.walls_key = "walls";
    p.walls = (*p.root)["walls"].as_array();
  }
  // named attitudes ([attitudes.NAME]: a rotation of the preset frame, the motion along +x)
  std::vector<std::string> attitudes;
  if (pr.has_table("attitudes")) {
    TableReader at = pr.table("attitudes");
    attitudes = at.keys();
    for (const std::string& k : attitudes) {
      TableReader one = at.table(k);
      one.string("description", "");
      read_rotation(one);  // (checked here, used below)
      one.finish();
    }
    at.finish();
  }
  p.rotation = read_preset_rotation(b, pr, attitudes, name, file, pb.spec.velocity);
  pr.finish();
  if (p.walls == nullptr || p.walls->empty())
    throw InputError(file.string(), p.walls_key, "", "a body preset needs at least one wall");
  b.require(b.has("material"), "material",
            "is required: the [materials] entry of the preset's walls (preset \"" + name + "\")");
  material_ref(b, "material", s);  // a scenario material, or the error naming those defined
  p.material = b.string("material");
  p.position = b.vec3("position", Vec3::Zero());
  if (!pb.kinematic) {
    b.require(!b.has("density"), "density",
              "a body preset gives the mass properties; override them with mass, "
              "centre_of_mass, inertia or principal_moments");
    read_mass_properties(b, pb.spec, false);  // the scenario's override the preset's
    pb.spec.com = p.position + p.rotation * pb.spec.com;
    pb.spec.inertia = p.rotation * pb.spec.inertia * p.rotation.transpose();
  }
  // the resolved scenario names no preset: the body's mass properties as numbers, and its walls
  // (add_preset_walls) as [[walls]] entries of the body
  for (const char* k : {"preset", "shape", "position", "material", "principal_moments", "attitude",
                        "rotation_axis", "rotation_angle"})
    b.erase(k);
  if (!pb.kinematic) {
    b.set("mass", pb.spec.mass);
    b.set("centre_of_mass", toml::array{pb.spec.com.x(), pb.spec.com.y(), pb.spec.com.z()});
    toml::array inertia;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inertia.push_back(pb.spec.inertia(r, c));
    b.set("inertia", std::move(inertia));
  }
  pb.preset = std::move(p);
}

PendingBody read_body(TableReader b, std::size_t index, const Scenario& s,
                      const std::filesystem::path& dir) {
  PendingBody pb;
  pb.prefix = "bodies." + std::to_string(index);
  pb.spec.name = b.string("name");
  require_output_name(b, "name", pb.spec.name);
  for (const auto& other : s.body_names)
    b.require(other != pb.spec.name, "name", "another body has this name");
  const std::string kind = b.string("kind", "dynamic");
  b.require(kind == "dynamic" || kind == "kinematic", "kind",
            "must be \"dynamic\" or \"kinematic\"");
  if (kind == "kinematic") {
    pb.kinematic = true;
    b.require(b.has_table("motion"), "motion", "a kinematic body needs [bodies.motion]");
    pb.motion = read_motion(b.table("motion"));
    if (b.has("preset")) read_body_preset(b, pb, s, dir);
    b.finish();
    return pb;
  }
  BodySpec& bs = pb.spec;
  bs.velocity = b.vec3("velocity", Vec3::Zero());
  bs.spin = b.vec3("spin", Vec3::Zero());
  bs.gravity = b.boolean("gravity", true);
  if (b.has("clearance")) {
    pb.clearance = b.number("clearance");
    b.require(pb.clearance >= 0, "clearance", "must be >= 0 (m)");
  }
  if (b.has("preset")) {
    read_body_preset(b, pb, s, dir);
  } else if (b.has("density")) {
    pb.density = b.number("density");
    b.require(pb.density > 0, "density", "must be > 0 (kg/m^3)");
    for (const char* k : {"mass", "centre_of_mass", "inertia", "principal_moments"})
      b.require(!b.has(k), k,
                "give either density (mass properties from the body's closed "
                "meshes) or mass, centre_of_mass and inertia, not both");
  } else {
    read_mass_properties(b, bs, true);
  }
  b.finish();
  return pb;
}

// Turns a preset wall's directions by R (world from preset frame), in the keys that give them:
// a rectangle's or disk's normal and u_axis, a cylinder's or cone's axis, a mesh's rotation
// (composed with its own).
void rotate_wall_keys(toml::table& w, const std::string& type, const Mat3& R,
                      const std::string& key, const std::string& file) {
  TableReader t(w, key, file);
  auto turn = [&](const char* k, const Vec3& fallback) {
    const Vec3 v = R * t.vec3(k, fallback);
    w.insert_or_assign(k, toml::array{v.x(), v.y(), v.z()});
  };
  if (type == "rectangle" || type == "disk") {
    turn("normal", Vec3::UnitZ());
    if (type == "rectangle") turn("u_axis", Vec3::UnitX());
  } else if (type == "cylinder" || type == "cone") {
    turn("axis", Vec3::UnitZ());
  } else if (type == "mesh") {
    const Eigen::AngleAxisd turned(R * read_rotation(t));
    const Vec3 axis = turned.axis();
    w.insert_or_assign("rotation_axis", toml::array{axis.x(), axis.y(), axis.z()});
    w.insert_or_assign("rotation_angle", turned.angle());
  }
}

// The walls of the preset bodies, after the scenario's [[walls]]: each read as the [[walls]]
// entry naming its body would be, named BODY_WALL (a '/' is not allowed in output names), of the
// scenario's material, moved by the body's `position`. A mesh file is found from the preset's
// folder (assets/bodies/ beside geometry/: the data folder's, installed or in the source tree).
void add_preset_walls(Scenario& s, const std::vector<PendingBody>& pending,
                      std::vector<std::string>& group_names, toml::table& root) {
  for (const PendingBody& pb : pending) {
    if (!pb.preset) continue;
    const BodyPreset& p = *pb.preset;
    const std::string file = p.file.string();
    const std::filesystem::path assets = p.file.parent_path().parent_path();
    for (std::size_t i = 0; i < p.walls->size(); ++i) {
      const std::string key = p.walls_key + "." + std::to_string(i);
      const toml::table* given = (*p.walls)[i].as_table();
      if (given == nullptr) throw InputError(file, key, "", "must be a table");
      toml::table w = *given;
      {
        TableReader check(w, key, file);
        check.require(!w.contains("body"), "body",
                      "a preset's wall belongs to the body that names the preset: no body key");
        check.require(!w.contains("material"), "material",
                      "a preset's walls take the material of the [[bodies]] entry that names the "
                      "preset (material = \"NAME\")");
        w.insert_or_assign("name",
                           pb.spec.name + "_" + check.string("name", "wall" + std::to_string(i)));
      }
      w.insert_or_assign("material", p.material);
      w.insert_or_assign("body", pb.spec.name);
      // moved by the body's position: the key that places each wall type (a mesh's defaults to
      // the origin)
      const std::string type = w["type"].value_or(std::string());
      const char* at = type == "plane"                        ? "point"
                       : type == "cylinder" || type == "cone" ? "base_center"
                       : type == "mesh"                       ? "position"
                                                              : "center";
      Vec3 origin = Vec3::Zero();
      if (const toml::array* a = w[at].as_array(); a && a->size() == 3)
        for (int c = 0; c < 3; ++c) origin[c] = (*a)[std::size_t(c)].value_or(0.0);
      else if (w.contains(at) || type != "mesh")
        origin = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // read_wall says why
      if (!std::isnan(origin.x())) {
        origin = p.position + p.rotation * origin;
        w.insert_or_assign(at, toml::array{origin.x(), origin.y(), origin.z()});
      }
      if (!p.rotation.isIdentity(0.0)) rotate_wall_keys(w, type, p.rotation, key, file);
      Wall wall = read_wall(TableReader(w, key, file), s, s.walls.size(), assets, group_names);
      for (const Wall& other : s.walls)
        if (other.name == wall.name)
          throw InputError(file, key + ".name", wall.name,
                           "another wall has this name (the preset's walls are named "
                           "BODY_WALL); wall names label the output");
      s.walls.push_back(std::move(wall));
      if (!root.contains("walls")) root.insert("walls", toml::array{});
      root["walls"].as_array()->push_back(std::move(w));  // as read: defaults and paths filled
    }
  }
}

// After the walls: kinematic bodies hand their motion to their walls, dynamic ones are
// renumbered (Wall::body indexes Scenario::bodies) and get their mass properties from meshes.
void attach_bodies(Scenario& s, const std::vector<PendingBody>& pending, const std::string& file) {
  std::vector<int> dynamic_index(pending.size(), -1);
  for (std::size_t k = 0; k < pending.size(); ++k)
    if (!pending[k].kinematic) {
      dynamic_index[k] = int(s.bodies.size());
      s.bodies.push_back(pending[k].spec);
      s.body_clearance.push_back(pending[k].clearance);
    }
  std::vector<int> walls_of(pending.size(), 0);
  // a kinematic body's walls move as one, as a dynamic body's: one surface group each
  int next_group = 0;
  for (const Wall& w : s.walls) next_group = std::max(next_group, w.group + 1);
  std::vector<int> group_of(pending.size(), -1);
  for (Wall& w : s.walls) {
    if (w.body < 0) continue;
    ++walls_of[w.body];
    if (pending[w.body].kinematic) {
      w.motion = pending[w.body].motion;
      if (group_of[w.body] < 0) group_of[w.body] = next_group++;
      w.group = group_of[w.body];
      w.body = -1;
    } else {
      w.body = dynamic_index[w.body];
    }
  }
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (walls_of[k] == 0)
      throw InputError(
          file, pending[k].prefix + ".name", pending[k].spec.name,
          "no wall belongs to this body (give walls body = \"" + pending[k].spec.name + "\")");
    if (pending[k].kinematic || pending[k].density == 0) continue;
    // mass properties of the body's closed meshes together, placed as at t = 0 (the meshes'
    // volumes add: meshes that overlap count the shared volume twice)
    TriangleMesh all;
    for (const Wall& w : s.walls) {
      if (w.body != dynamic_index[k]) continue;
      if (w.shape != WallShape::kMesh) continue;
      const std::uint32_t base = all.vertices.size();
      for (const Vec3& v : w.mesh->mesh.vertices) all.vertices.push_back(w.origin0 + w.frame0 * v);
      for (auto t : w.mesh->mesh.triangles)
        all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      if (!w.mesh->closed)
        throw InputError(file, pending[k].prefix + ".density", std::to_string(pending[k].density),
                         "mass properties need closed meshes, but wall '" + w.name + "' (" +
                             w.mesh->mesh.source +
                             ") is open: " + std::to_string(boundary_edge_count(w.mesh->mesh)) +
                             " boundary edges; give mass, centre_of_mass and inertia instead");
    }
    if (all.triangles.empty())
      throw InputError(file, pending[k].prefix + ".density", std::to_string(pending[k].density),
                       "the body has no mesh wall to compute its mass properties from; give "
                       "mass, centre_of_mass and inertia instead");
    const MassProperties mp = mass_properties(all, pending[k].density);
    BodySpec& bs = s.bodies[dynamic_index[k]];
    bs.mass = mp.mass;
    bs.com = mp.centre_of_mass;
    bs.inertia = mp.inertia_about_com;
  }
}

// A mesh the bed settles against is part of the bed's inputs by its content, not its name.
std::string mesh_fingerprint(const std::vector<Wall>& walls) {
  std::string text;
  for (const Wall& w : walls) {
    if (w.shape != WallShape::kMesh || w.body >= 0) continue;
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the welded vertices and triangles
    auto mix = [&](const void* data, std::size_t bytes) {
      const unsigned char* b = static_cast<const unsigned char*>(data);
      for (std::size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
    };
    mix(w.mesh->mesh.vertices.data(), w.mesh->mesh.vertices.size() * sizeof(Vec3));
    mix(w.mesh->mesh.triangles.data(), w.mesh->mesh.triangles.size() * 3 * sizeof(std::uint32_t));
    text += "\nmesh " + w.name + " content " + std::to_string(h);
  }
  return text;
}

// The six numbers of a hysteretic spring from a table (the preset file or [joints.force]); with
// `all`, each is required.
void read_spring_fields(TableReader& t, HystereticSpringLaw& law, bool all) {
  auto number = [&](const char* key, double& x) { x = all ? t.number(key) : t.number(key, x); };
  number("threshold", law.threshold);
  number("compress_f0", law.compress_f0);
  number("compress_slope", law.compress_slope);
  number("extend_f0", law.extend_f0);
  number("extend_slope", law.extend_slope);
  number("stroke", law.stroke);
}

// [joints.force]: law = "linear" (preload, stiffness, damping) or "hysteretic" (the thesis'
// Eq. 3.6-3.12 in general form, from a preset in assets/springs and/or the six keys).
void read_axial_law(TableReader& j, TableReader f, JointSpec& js,
                    const std::filesystem::path& dir) {
  const std::string law = f.string("law", "linear");
  f.require(law == "linear" || law == "hysteretic", "law",
            "unknown force law (known: \"linear\", \"hysteretic\")");
  if (law == "linear") {
    js.law.preload = f.number("preload", 0.0);
    js.law.stiffness = f.number("stiffness", 0.0);
    js.law.damping = f.number("damping", 0.0);
    f.require(js.law.stiffness >= 0, "stiffness", "must be >= 0 (N/m)");
    f.require(js.law.damping >= 0, "damping", "must be >= 0 (N s/m)");
    f.finish();
    return;
  }
  js.law_kind = AxialLawKind::kHysteretic;
  HystereticSpringLaw& s = js.spring;
  const bool preset = f.has("preset");
  if (preset) {
    const std::string name = f.string("preset");
    const auto file = find_asset(std::filesystem::path("springs") / (name + ".toml"), dir);
    if (file.empty())
      throw InputError(f.file(), f.full("preset"), name,
                       "no such preset in assets/springs (tagsam_arm, ...)");
    const toml::table pt = parse_file(file);
    TableReader pr(pt, "", file.string());
    pr.string("description", "");
    read_spring_fields(pr, s, true);
    pr.finish();
  }
  read_spring_fields(f, s, !preset);  // (writes the preset's values into the resolved scenario)
  f.erase("preset");
  f.require(s.stroke > 0, "stroke", "must be > 0 (m)");
  f.require(s.threshold >= 0, "threshold", "must be >= 0 (N)");
  f.require(s.compress_f0 >= 0, "compress_f0", "must be >= 0 (N)");
  f.require(s.extend_f0 >= 0, "extend_f0", "must be >= 0 (N)");
  f.require(s.compress_slope >= 0, "compress_slope", "must be >= 0 (N/m)");
  f.require(s.extend_slope >= 0, "extend_slope", "must be >= 0 (N/m)");
  // hysteresis: a spring at rest carries the loads between the two branches' forces
  f.require(s.extending(0) <= s.compressing(0), "extend_f0",
            "must not exceed compress_f0: extending, the spring pushes no harder than compressing");
  f.require(s.extending(s.stroke) <= s.compressing(s.stroke), "extend_slope",
            "gives an extending force above the compressing one at the full stroke: "
            "extend_f0 + extend_slope stroke must not exceed compress_f0 + compress_slope stroke");
  f.finish();
  for (const char* k : {"lower", "upper"})
    j.require(!j.has(k), k,
              "a hysteretic spring's stops are 0 and -stroke: give joints.force.stroke instead");
  js.lower = -s.stroke;
  js.upper = 0;
}

// [[thrusters]]: a force and torque in a dynamic body's frame on a schedule.
ThrusterSpec read_thruster(TableReader t, std::size_t index, const Scenario& s) {
  ThrusterSpec th;
  th.name = t.string("name", "thruster" + std::to_string(index));
  const std::string body = t.string("body");
  th.body = -1;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == body) th.body = int(b);
  t.require(th.body >= 0, "body", "no dynamic [[bodies]] entry has this name");
  th.force = t.vec3("force", Vec3::Zero());
  th.torque = t.vec3("torque", Vec3::Zero());
  th.point = t.vec3("point", Vec3::Zero());
  const std::string trigger = t.string("trigger", "time");
  t.require(trigger == "time" || trigger == "first_contact", "trigger",
            "must be \"time\" (start is a time) or \"first_contact\" (start is a delay after "
            "the body's first grain contact)");
  th.trigger = trigger == "time" ? ThrusterTrigger::kTime : ThrusterTrigger::kFirstContact;
  th.trigger_body = th.body;
  if (t.has("trigger_body")) {
    t.require(trigger == "first_contact", "trigger_body", "belongs to trigger = \"first_contact\"");
    const std::string name = t.string("trigger_body");
    th.trigger_body = -1;
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      if (s.bodies[b].name == name) th.trigger_body = int(b);
    t.require(th.trigger_body >= 0, "trigger_body", "no dynamic [[bodies]] entry has this name");
  }
  th.start = t.number("start", 0.0);
  t.require(th.start >= 0, "start", "must be >= 0 (s)");
  t.require(!(t.has("duration") && t.has("stop")), "stop", "give duration or stop, not both");
  th.duration = t.number("duration", th.duration);
  t.require(th.duration > 0, "duration", "must be > 0 (s)");
  th.stop = t.number("stop", th.stop);
  t.require(th.stop > th.start || trigger != "time", "stop", "must be after start (s)");
  t.require(th.stop > 0, "stop", "must be > 0 (s)");
  t.finish();
  return th;
}

JointSpec read_joint(TableReader j, std::size_t index, const std::vector<PendingBody>& pending,
                     const std::filesystem::path& dir) {
  JointSpec js;
  js.name = j.string("name", "joint" + std::to_string(index));
  require_output_name(j, "name", js.name);
  const std::string type = j.string("type");
  j.require(type == "fixed" || type == "prismatic", "type", "must be \"fixed\" or \"prismatic\"");
  js.kind = type == "fixed" ? JointKind::kFixed : JointKind::kPrismatic;
  auto body_ref = [&](const char* key, bool world_ok) {
    const std::string name = world_ok ? j.string(key, "world") : j.string(key);
    if (world_ok && name == "world") return -1;
    for (std::size_t k = 0; k < pending.size(); ++k)
      if (pending[k].spec.name == name) {
        j.require(!pending[k].kinematic, key,
                  "joints connect dynamic bodies (or a dynamic body and \"world\")");
        int d = 0;
        for (std::size_t q = 0; q < k; ++q) d += pending[q].kinematic ? 0 : 1;
        return d;
      }
    j.require(false, key,
              std::string("no [[bodies]] entry has this name") +
                  (world_ok ? " (or \"world\" for the fixed frame)" : ""));
    return -1;
  };
  js.body_a = body_ref("body_a", true);
  js.body_b = body_ref("body_b", false);
  j.require(js.body_a != js.body_b, "body_b", "must differ from body_a");
  js.anchor = j.vec3("anchor");
  if (js.kind == JointKind::kPrismatic) {
    js.axis = unit(j, "axis", Vec3::UnitZ());
    js.lower = j.number("lower", js.lower);
    js.upper = j.number("upper", js.upper);
    j.forget("lower");  // absent: no limit (and a hysteretic spring's stops are its own)
    j.forget("upper");
    j.require(js.lower <= 0, "lower",
              "the limits must bracket the initial extension 0: lower <= 0 <= upper (m)");
    j.require(js.upper >= 0, "upper",
              "the limits must bracket the initial extension 0: lower <= 0 <= upper (m)");
    if (j.has_table("force")) read_axial_law(j, j.table("force"), js, dir);
  }
  j.finish();
  return js;
}

// A number for every axis, or one number for all three.
Vec3 per_axis(TableReader& t, const std::string& key, const Vec3& fallback) {
  if (!t.has(key)) return t.vec3(key, fallback);  // (fills the fallback in)
  if (t.is_array(key)) return t.vec3(key);
  return Vec3::Constant(t.number(key));
}

// The error model of one triad, each key given overriding `e` (a preset's values).
void read_imu_channel(TableReader t, ImuChannelErrors& e, const char* rate_unit,
                      const char* delta_unit) {
  const std::string r(rate_unit), d(delta_unit);
  e.noise_density = per_axis(t, "noise_density", e.noise_density);
  t.require(e.noise_density.minCoeff() >= 0, "noise_density", "must be >= 0 (" + r + "/sqrt(Hz))");
  e.bias = per_axis(t, "bias", e.bias);
  e.bias_random_walk = per_axis(t, "bias_random_walk", e.bias_random_walk);
  t.require(e.bias_random_walk.minCoeff() >= 0, "bias_random_walk",
            "must be >= 0 (" + r + "/s/sqrt(Hz) = " + r + "/sqrt(s))");
  e.scale_factor = per_axis(t, "scale_factor", e.scale_factor);
  t.require(e.scale_factor.minCoeff() > -1, "scale_factor",
            "must be > -1 (a fraction: 1e-4 = 100 ppm)");
  if (t.has("misalignment")) {
    const std::vector<double> m = t.numbers("misalignment");
    t.require(m.size() == 9, "misalignment",
              "must be the 9 entries of the small-angle matrix, row by row (rad)");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) e.misalignment(i, j) = m[3 * i + j];
    t.require(e.misalignment.diagonal().isZero(0), "misalignment",
              "must have a zero diagonal (the scale factor is scale_factor)");
  } else {
    toml::array m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m.push_back(e.misalignment(i, j));
    t.set("misalignment", std::move(m));
  }
  e.quantum = t.number("quantum", e.quantum);
  t.require(e.quantum >= 0, "quantum", "must be >= 0 (" + d + "); 0 = not quantised");
  e.range = t.number("range", e.range);
  t.require(e.range >= 0, "range", "must be >= 0 (" + r + "); 0 = no saturation");
  t.finish();
}

void read_imu_channels(TableReader& t, ImuSpec& m) {
  t.ensure_table("accelerometer");  // (the resolved scenario writes both triads' values)
  t.ensure_table("gyro");
  if (t.has("accelerometer"))
    read_imu_channel(t.table("accelerometer"), m.accelerometer, "m/s^2", "m/s");
  if (t.has("gyro")) read_imu_channel(t.table("gyro"), m.gyro, "rad/s", "rad");
}

// A [[sensors]] entry: the IMU's body, mount, rate and error model (a preset's, then its own).
ImuSpec read_sensor(TableReader t, const Scenario& s, const std::filesystem::path& scenario_dir) {
  ImuSpec m;
  const std::string type = t.string("type");
  t.require(type == "imu", "type", "unknown sensor (known: imu)");
  m.name = t.string("name");
  for (const ImuSpec& other : s.sensors)
    t.require(other.name != m.name, "name", "another sensor has this name; names label the output");
  t.require(!m.name.empty() && m.name.find_first_of("/:") == std::string::npos, "name",
            "must be non-empty and hold no '/' or ':' (it names an HDF5 group and a CSV file)");
  const std::string body = t.string("body");
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (s.bodies[b].name == body) m.body = int(b);
  t.require(m.body >= 0, "body", "no dynamic [[bodies]] entry has this name");
  if (t.has("preset")) {
    const std::string preset = t.string("preset");
    const auto file = find_asset(std::filesystem::path("imu") / (preset + ".toml"), scenario_dir);
    if (file.empty())
      throw InputError(t.file(), t.full("preset"), "\"" + preset + "\"",
                       "no such preset in assets/imu (hg1700, hg9900)");
    const toml::table pt = parse_file(file);
    TableReader pr(pt, "", file.string());
    pr.string("description", "");
    pr.strings("sources");
    m.rate = pr.number("rate", m.rate);
    read_imu_channels(pr, m);
    pr.finish();
  }
  m.position = t.vec3("position", Vec3::Zero());
  if (t.has("orientation")) {
    const std::vector<double> q = t.numbers("orientation");
    t.require(q.size() == 4, "orientation",
              "must be a unit quaternion [w, x, y, z] taking sensor axes to body axes");
    const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    t.require(std::abs(quat.norm() - 1) < 1e-6, "orientation",
              "must be a unit quaternion [w, x, y, z] (|q| = 1 within 1e-6)");
    m.orientation = quat.normalized();
  }
  m.rate = t.number("rate", m.rate);
  t.require(m.rate > 0, "rate", "must be > 0 (Hz)");
  m.noise = t.boolean("noise", m.noise);
  const std::int64_t seed = t.integer("seed", 1);
  t.require(seed >= 0, "seed", "must be >= 0");
  m.seed = std::uint64_t(seed);
  read_imu_channels(t, m);
  t.finish();
  t.erase("preset");  // its values are written in the resolved scenario
  return m;
}

}  // namespace

std::filesystem::path find_asset(const std::filesystem::path& relative,
                                 const std::filesystem::path& scenario_dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates = {scenario_dir / "assets" / relative,
                                      scenario_dir / ".." / "assets" / relative};
  for (const fs::path& d : data_dirs()) candidates.push_back(d / "assets" / relative);
  std::error_code ec;  // (a name too long for the file system is not there: no exception)
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) return c;
  return {};
}

std::string grain_count_problem(std::uint64_t count) {
  // Neighbour-list rows and partners index grains with 32-bit integers.
  if (count > std::numeric_limits<std::uint32_t>::max())
    return "at most " + std::to_string(std::numeric_limits<std::uint32_t>::max()) +
           " grains (32-bit grain indices)";
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return "";
  const double machine = double(pages) * double(page);                // bytes
  const double needed = double(count) * double(kStateBytesPerGrain);  // bytes
  if (needed <= machine) return "";
  std::ostringstream m;
  m.precision(3);
  m << "the state of " << count << " grains needs at least " << needed / 1e9 << " GB ("
    << kStateBytesPerGrain << " B a grain), more than this machine's " << machine / 1e9
    << " GB of memory";
  return m.str();
}

Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides) {
  return parse_scenario(read_text(path), path, overrides);
}

Scenario parse_scenario(std::string_view text, const std::filesystem::path& path,
                        const std::vector<std::string>& overrides) {
  Scenario s;
  s.path = path;
  const std::string file = path.string();
  toml::table root = parse_text(text, path);
  for (const auto& o : overrides) apply_override(root, o, file);
  const std::filesystem::path dir = path.parent_path();
  TableReader top(root, "", file);

  {
    TableReader t = top.table("simulation");
    s.name = t.string("name", path.stem().string());
    require_output_name(t, "name", s.name);  // the stem of the run's files
    s.duration = t.number("duration");
    t.require(s.duration > 0, "duration", "must be > 0 (s)");
    s.gravity = t.vec3("gravity", Vec3::Zero());
    const std::int64_t threads = t.integer("threads", 1);
    t.require(threads >= 1 && threads <= kMaxThreads, "threads",
              "must lie in [1, " + std::to_string(kMaxThreads) + "]");
    s.threads = static_cast<int>(threads);
    s.max_overlap_ratio = t.number("max_overlap_ratio", s.max_overlap_ratio);
    t.require(s.max_overlap_ratio > 0, "max_overlap_ratio", "must be > 0");
    s.max_initial_overlap = t.number("max_initial_overlap", s.max_initial_overlap);
    t.require(s.max_initial_overlap >= 0, "max_initial_overlap", "must be >= 0");
    s.body_collisions = t.boolean("body_collisions", false);
    s.resort_every = t.integer("resort_every", s.resort_every);
    t.require(s.resort_every >= 0, "resort_every", "must be >= 0 (steps; 0 = never)");
    s.adapt_threads = t.boolean("adapt_threads", s.adapt_threads);
    s.ballistic_skip = t.boolean("ballistic_skip", s.ballistic_skip);
    s.ballistic_grain_speed = t.number("ballistic_grain_speed", s.ballistic_grain_speed);
    t.require(s.ballistic_grain_speed > 0, "ballistic_grain_speed", "must be > 0 (m/s)");
    t.finish();
  }

  if (top.has_table("periodic")) {  // (the check against the interaction range is the set-up's)
    TableReader t = top.table("periodic");
    for (int a = 0; a < 3; ++a) {
      const std::string key(1, "xyz"[a]);
      if (!t.has(key)) continue;
      const std::vector<double> b = t.numbers(key);
      t.require(b.size() == 2 && b[0] < b[1], key,
                "must be [lo, hi] with lo < hi: the box's bounds along " + key + " (m)");
      s.box.periodic[a] = true;
      s.box.lo[a] = b[0];
      s.box.hi[a] = b[1];
    }
    if (t.has("follow")) t.string("follow");  // (a body's name: resolved once bodies are read)
    s.fresh_bed = t.boolean("fresh_bed", false);
    t.finish();
    t.require(s.box.any(), "x", "[periodic] needs at least one of x, y, z = [lo, hi] (m)");
  }

  {
    TableReader mats = top.table("materials");
    for (const std::string& name : mats.keys()) {
      s.material_index[name] = static_cast<std::uint16_t>(s.materials.size());
      s.materials.push_back(read_material(mats.table(name), name, dir));
    }
    mats.finish();
    top.require(!s.materials.empty(), "materials", "at least one material is needed");
  }

  top.ensure_table("contact");  // (its defaults are filled into the resolved scenario)
  top.ensure_table("timestep");
  top.ensure_table("output");
  if (top.has("contact")) {
    TableReader t = top.table("contact");
    ContactSettings& c = s.contact;
    if (t.number_or_auto("k_n", c.k_n))
      t.require(c.k_n > 0, "k_n", "must be > 0 (N/m) or \"auto\"");
    c.k_t_over_k_n = t.number("k_t_over_k_n", c.k_t_over_k_n);
    t.require(c.k_t_over_k_n > 0, "k_t_over_k_n", "must be > 0");
    c.k_r_over_k_t = t.number("k_r_over_k_t", c.k_r_over_k_t);
    t.require(c.k_r_over_k_t > 0, "k_r_over_k_t", "must be > 0");
    c.k_tw_over_k_t = t.number("k_tw_over_k_t", c.k_tw_over_k_t);
    t.require(c.k_tw_over_k_t > 0, "k_tw_over_k_t", "must be > 0");
    c.models = read_models(t, c.models);
    for (const SubModelInfo& m : registered_sub_models())  // the resolved scenario names them
      if (m.value == model_value(c.models, m.stage))
        t.set(std::string(m.stage), std::string(m.name));
    for (TableReader p : t.tables("pair")) {
      const std::vector<std::string> names = p.strings("materials");
      p.require(names.size() == 2, "materials", "must name two materials: [\"a\", \"b\"]");
      MaterialPairOverride o;
      for (int k = 0; k < 2; ++k) {
        auto it = s.material_index.find(names[k]);
        p.require(it != s.material_index.end(), "materials", "names an unknown material");
        (k == 0 ? o.a : o.b) = it->second;
      }
      o.mixed = mix_materials(s.materials[o.a], s.materials[o.b]);
      read_material_fields(p, o.mixed);
      // a pair gives only what it overrides (and its key `cohesion` is a material's value or
      // the cohesion sub-model): no defaults filled in
      p.forget_filled();
      // the pair's own sub-models, stage by stage, the others those of [contact]
      for (const char* stage : {"normal", "tangential", "rolling", "twisting", "cohesion"})
        o.has_models = o.has_models || p.has(stage);
      o.models = read_models(p, c.models);
      p.finish();
      s.pair_overrides.push_back(o);
    }
    t.finish();
  }
  {
    // a material of a Hertz-Mindlin pair must have its Young's modulus
    auto elastic = [](const ContactModelChoice& m) {
      return m.normal == NormalModel::kHertz || m.tangential == TangentialModel::kMindlin;
    };
    auto need_modulus = [&](std::uint16_t k, const ContactModelChoice& m) {
      if (!elastic(m) || s.materials[k].youngs_modulus > 0) return;
      throw InputError(s.path.string(), "materials." + s.materials[k].name + ".youngs_modulus", "",
                       "required (Pa, > 0) by normal = \"hertz\" or tangential = \"mindlin\"");
    };
    for (std::size_t k = 0; k < s.materials.size(); ++k)
      need_modulus(std::uint16_t(k), s.contact.models);
    for (const auto& o : s.pair_overrides)
      if (o.has_models) {
        need_modulus(o.a, o.models);
        need_modulus(o.b, o.models);
      }
  }

  if (top.has("timestep")) {
    TableReader t = top.table("timestep");
    TimestepSpec& ts = s.timestep;
    if (t.number_or_auto("dt", ts.dt)) t.require(ts.dt > 0, "dt", "must be > 0 (s) or \"auto\"");
    ts.steps_per_contact = t.number("steps_per_contact", ts.steps_per_contact);
    t.require(ts.steps_per_contact >= 1, "steps_per_contact", "must be >= 1");
    ts.min_steps_per_contact = t.number("min_steps_per_contact", ts.min_steps_per_contact);
    t.require(ts.min_steps_per_contact >= 1, "min_steps_per_contact", "must be >= 1");
    ts.v_max = t.number("v_max", ts.v_max);
    t.require(ts.v_max >= 0, "v_max", "must be >= 0 (m/s)");
    ts.overlap_max = t.number("overlap_max", ts.overlap_max);
    t.require(ts.overlap_max > 0 && ts.overlap_max < 1, "overlap_max", "must lie in (0, 1)");
    ts.bed_height = t.number("bed_height", ts.bed_height);
    t.require(ts.bed_height >= 0, "bed_height", "must be >= 0 (m); 0 = estimated from the bed");
    ts.packing_fraction = t.number("packing_fraction", ts.packing_fraction);
    t.require(ts.packing_fraction > 0 && ts.packing_fraction < 1, "packing_fraction",
              "must lie in (0, 1)");
    ts.skin = t.number("skin", ts.skin);
    t.require(ts.skin >= 0, "skin", "must be >= 0 (m)");
    t.finish();
  }

  // [[bodies]] before [[walls]] (walls name their body), mass properties after (from meshes).
  std::vector<PendingBody> pending;
  for (TableReader b : top.tables("bodies")) {
    pending.push_back(read_body(b, pending.size(), s, dir));
    s.body_names.push_back(pending.back().spec.name);
    if (const auto& preset = pending.back().preset) {
      std::ostringstream text;  // the preset's tables, as read (not its comments)
      text << "\nbody preset " << preset->file.filename().string() << "\n" << *preset->root;
      s.body_presets += text.str();
      // a kinematic body's walls are part of the bed's inputs: its preset's content, not its name
      if (pending.back().kinematic) s.bed_inputs += text.str();
    }
  }
  {
    std::size_t i = 0;
    std::vector<std::string> group_names;
    for (TableReader w : top.tables("walls")) {
      s.walls.push_back(read_wall(w, s, i, dir, group_names));
      // a group is one rigid surface: its walls must move alike
      for (std::size_t k = 0; k + 1 < s.walls.size(); ++k)
        if (s.walls.back().group >= 0 && s.walls[k].group == s.walls.back().group &&
            !same_motion(s.walls[k].motion, s.walls.back().motion))
          throw InputError(file, "walls." + std::to_string(i) + ".motion", "",
                           "the walls of group \"" + group_names[s.walls.back().group] +
                               "\" are one surface and must move alike, but wall '" +
                               s.walls[k].name + "' moves otherwise");
      for (std::size_t k = 0; k + 1 < s.walls.size(); ++k)
        if (s.walls[k].name == s.walls.back().name)
          throw InputError(file, "walls." + std::to_string(i) + ".name", s.walls.back().name,
                           "another wall has this name; wall names label the output");
      ++i;
    }
    add_preset_walls(s, pending, group_names, root);
    attach_bodies(s, pending, file);
  }
  if (s.body_collisions)
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      const Wall& wall = s.walls[w];
      if (wall.body >= 0 && wall.shape != WallShape::kMesh &&
          !(wall.shape == WallShape::kSphereShell && wall.side == WallSide::kOuter))
        throw InputError(file, "simulation.body_collisions", "true",
                         "Bullet's collisions between bodies take the shapes of mesh walls "
                         "(their convex hulls) and outer shells; wall '" +
                             wall.name + "' of a body is neither");
    }
  for (TableReader j : top.tables("joints")) {
    s.joints.push_back(read_joint(j, s.joints.size(), pending, dir));
    for (std::size_t k = 0; k + 1 < s.joints.size(); ++k)
      if (s.joints[k].name == s.joints.back().name)
        throw InputError(file, "joints." + std::to_string(s.joints.size() - 1) + ".name",
                         s.joints.back().name,
                         "another joint has this name; joint names label the output");
  }
  if (top.has_table("periodic")) {  // [periodic] follow, now that the bodies are known
    TableReader t = top.table("periodic");
    if (t.has("follow")) s.follow = read_dynamic_body(t, s, "follow");
    t.require(!s.fresh_bed || s.follow >= 0, "fresh_bed",
              "needs follow = \"BODY\": the bed is renewed under the body the box follows");
    for (const Wall& w : s.walls) {  // the bed may be moved along the periodic axes
      if (!s.fresh_bed || w.body >= 0) continue;
      t.require(w.fixed_plane_across(s.box.periodic), "fresh_bed",
                "needs every wall that is no body's to be a fixed plane whose normal lies across "
                "the periodic axes (a bed moved along them must rest on it as before); wall '" +
                    w.name + "' is not");
    }
  }
  for (TableReader t : top.tables("thrusters"))
    s.thrusters.push_back(read_thruster(t, s.thrusters.size(), s));

  // A run of bodies on planes that stop them needs no grains (a lander test on a rigid floor).
  const bool floor_only =
      !s.bodies.empty() &&
      std::any_of(s.walls.begin(), s.walls.end(), [](const Wall& w) { return w.body_contact; });
  if (!floor_only || top.has_table("grains")) {
    TableReader g = top.table("grains");
    if (g.has("checkpoint")) {
      s.grains_checkpoint = g.string("checkpoint");
      g.set("checkpoint", absolute_path(s.grains_checkpoint));  // (read from the working folder)
    }
    if (g.has("file")) {
      read_file_grains(g, s, dir);
    } else {
      for (const char* k : {"file_material", "file_types"})
        g.require(!g.has(k), k, "belongs to grains.file, which is not given");
    }
    if (g.has("bed")) {
      TableReader b = g.table("bed");
      BedSpec& bed = s.bed;
      bed.enabled = true;
      if (!b.has("count")) b.missing("count");
      const std::int64_t count = b.integer("count", 0);
      b.require(count > 0, "count", "must be > 0");
      const std::string too_many = grain_count_problem(std::uint64_t(count));
      b.require(too_many.empty(), "count", too_many);
      bed.count = static_cast<std::size_t>(count);
      bed.material = material_ref(b, "material", s);
      bed.size = read_size(b.table("size"));
      bed.region = read_region(b.table("region"));
      {  // a region across a periodic face would place grains over their own images
        Vec3 lo, hi;
        bed.region.bounds(lo, hi);
        for (int a = 0; a < 3; ++a)
          b.require(
              !s.box.periodic[a] || (lo[a] >= s.box.lo[a] - 1e-12 && hi[a] <= s.box.hi[a] + 1e-12),
              "region",
              std::string("must lie inside the [periodic] box along ") + "xyz"[a] + " (" +
                  std::to_string(s.box.lo[a]) + " to " + std::to_string(s.box.hi[a]) + " m)");
      }
      bed.gap = b.number("gap", bed.gap);
      b.require(bed.gap >= 0, "gap", "must be >= 0");
      bed.seed = static_cast<std::uint64_t>(b.integer("seed", 1));
      bed.save = b.string("save", "");
      if (!bed.save.empty()) b.set("save", absolute_path(bed.save));  // (as checkpoint)
      if (b.has("settle")) {
        TableReader st = b.table("settle");
        bed.settle_time_max = st.number("time_max", bed.settle_time_max);
        st.require(bed.settle_time_max > 0, "time_max", "must be > 0 (s)");
        bed.relax_time_max = st.number("relax_time_max", bed.settle_time_max);
        st.require(bed.relax_time_max > 0, "relax_time_max", "must be > 0 (s)");
        bed.settle_ke_per_grain = st.number("ke_per_grain", bed.settle_ke_per_grain);
        st.require(bed.settle_ke_per_grain >= 0, "ke_per_grain", "must be >= 0 (J)");
        if (st.has("gravity")) bed.settle_gravity = st.vec3("gravity");
        bed.settle_stiffness_factor = st.number("stiffness_factor", 1.0);
        st.require(bed.settle_stiffness_factor > 0 && bed.settle_stiffness_factor <= 100,
                   "stiffness_factor", "must lie in (0, 100]");
        bed.unload_time = st.number("unload_time", 0.0);
        st.require(bed.unload_time >= 0, "unload_time", "must be >= 0 (s; 0 = automatic)");
        st.finish();
      }
      b.finish();
    }
    for (TableReader e : g.tables("list")) {
      GrainSpec gs;
      gs.name = e.string("name", "");
      if (e.has("name")) require_output_name(e, "name", gs.name);
      gs.position = e.vec3("position");
      gs.velocity = e.vec3("velocity", Vec3::Zero());
      gs.spin = e.vec3("spin", Vec3::Zero());
      gs.radius = e.number("radius");
      e.require(gs.radius > 0, "radius", "must be > 0 (m)");
      gs.material = material_ref(e, "material", s);
      gs.density = e.number("density", 0.0);
      e.require(gs.density >= 0, "density", "must be > 0 (kg/m^3), or absent for the material's");
      if (gs.density == 0) e.set("density", s.materials[gs.material].density);
      gs.fixed = e.boolean("fixed", false);
      e.require(!gs.fixed || (gs.velocity.isZero() && gs.spin.isZero()), "fixed",
                "a fixed grain is at rest: give it no velocity or spin");
      gs.with_bed = e.boolean("with_bed", false);
      e.require(!gs.with_bed || s.bed.enabled, "with_bed",
                "needs a [grains.bed] to settle with (the grain is placed before it)");
      e.finish();
      for (const GrainSpec& other : s.grains)
        e.require(gs.name.empty() || other.name != gs.name, "name",
                  "another [[grains.list]] entry has this name");
      s.grains.push_back(gs);
    }
    if (g.has("fixed_below")) s.fixed_below = g.number("fixed_below");
    g.require(floor_only || s.bed.enabled || !s.grains.empty() || !s.grains_checkpoint.empty() ||
                  !s.file_grains.empty(),
              "bed",
              "no grains: give [grains.bed], [[grains.list]], grains.checkpoint or grains.file");
    g.finish();
  }

  if (top.has("output")) {
    TableReader t = top.table("output");
    OutputSpec& o = s.output;
    o.snapshot_interval = t.number("snapshot_interval", o.snapshot_interval);
    o.timeseries_interval = t.number("timeseries_interval", o.timeseries_interval);
    o.checkpoint_interval = t.number("checkpoint_interval", o.checkpoint_interval);
    o.checkpoint_wall_interval = t.number("checkpoint_wall_interval", o.checkpoint_wall_interval);
    o.progress_interval = t.number("progress_interval", o.progress_interval);
    o.body_contacts = t.boolean("body_contacts", o.body_contacts);
    t.require(o.snapshot_interval >= 0, "snapshot_interval", "must be >= 0 (s)");
    t.require(o.timeseries_interval >= 0, "timeseries_interval", "must be >= 0 (s)");
    t.require(o.checkpoint_interval >= 0, "checkpoint_interval", "must be >= 0 (s)");
    t.require(o.checkpoint_wall_interval >= 0, "checkpoint_wall_interval",
              "must be >= 0 (s of wall-clock time; 0 = off)");
    t.require(o.progress_interval >= 0, "progress_interval", "must be >= 0 (s)");
    t.finish();
  }

  for (TableReader p : top.tables("probes")) {
    ProbeSpec ps;
    ps.type = p.string("type");
    p.require(ps.type == "penetration" || ps.type == "touchdown" || ps.type == "bounce", "type",
              "unknown probe (known: penetration, touchdown, bounce)");
    if (ps.type == "touchdown") {
      s.probes.push_back(read_touchdown_probe(p, s));
      continue;
    }
    if (ps.type == "bounce") {
      s.probes.push_back(read_bounce_probe(p, s));
      continue;
    }
    p.require(p.has("grain") != p.has("body"), "grain",
              "a penetration probe follows one grain or one body: give grain or body");
    if (p.has("grain")) {
      ps.grain = p.string("grain");
      bool found = false;
      for (const auto& g : s.grains) found = found || g.name == ps.grain;
      p.require(found, "grain", "no [[grains.list]] entry has this name");
    } else {
      ps.body = s.bodies[std::size_t(read_dynamic_body(p, s, "body"))].name;
    }
    // a probe's column is named by its grain or body: two probes of one name would share it
    const std::string& name = ps.grain.empty() ? ps.body : ps.grain;
    for (const ProbeSpec& other : s.probes)
      p.require(
          other.type != "penetration" || (other.grain.empty() ? other.body : other.grain) != name,
          ps.grain.empty() ? "body" : "grain",
          "another probe has this name already (a probe's grain or body names its output)");
    ps.column_radius = p.number("column_radius", 0.0);
    p.require(ps.column_radius >= 0, "column_radius", "must be >= 0 (m); 0 = the grain's radius");
    ps.surface_given = p.has("surface_z");
    if (ps.surface_given) ps.surface_z = p.number("surface_z");
    // the surface is measured from bed grains (bed, file or checkpoint): without any, it is given
    const bool bed_grains = s.bed.enabled || !s.file_grains.empty() || !s.grains_checkpoint.empty();
    p.require(ps.surface_given || bed_grains, "surface_z",
              "is required in a run without bed grains (no [grains.bed], grains.file or "
              "grains.checkpoint to measure the surface from): the bed surface's height, m");
    p.finish();
    s.probes.push_back(ps);
  }
  for (TableReader t : top.tables("sensors")) s.sensors.push_back(read_sensor(t, s, dir));
  top.finish();

  // The reading filled the defaults and presets into `root`: it is the resolved scenario, and
  // what the cache of a settled bed is keyed on (the bed's inputs, read as the run uses them).
  s.resolved_toml = toml_text(root);
  {
    toml::table inputs;
    for (const char* k : {"materials", "contact", "timestep"})
      if (const toml::node* n = root.get(k)) inputs.insert(k, *n);
    // the bed's fingerprint holds the derived k_n and dt: "auto" and the number they derive
    // to (the resolved scenario's) are one bed
    if (toml::table* c = inputs["contact"].as_table()) c->erase("k_n");
    if (toml::table* t = inputs["timestep"].as_table()) t->erase("dt");
    // walls, less those of dynamic bodies (they arrive after settling)
    std::set<std::string> dynamic;
    toml::array kinematic;  // their motion places their walls while the bed settles
    if (const toml::array* bodies = root["bodies"].as_array())
      for (const toml::node& b : *bodies)
        if (const toml::table* t = b.as_table()) {
          if ((*t)["kind"].value_or(std::string("dynamic")) == "dynamic")
            dynamic.insert((*t)["name"].value_or(std::string()));
          else
            kinematic.push_back(b);
        }
    if (!kinematic.empty()) inputs.insert("kinematic_bodies", kinematic);
    if (const toml::array* walls = root["walls"].as_array()) {
      toml::array kept;
      for (const toml::node& w : *walls) {
        const toml::table* t = w.as_table();
        if (t && t->contains("body") && dynamic.count((*t)["body"].value_or(std::string())))
          continue;
        if (!t) {
          kept.push_back(w);
          continue;
        }
        // (a plane's contact with bodies, body_contact and body_k_n, makes no other bed: a bed
        // saved before those keys existed is still this one)
        toml::table grains_see = *t;
        grains_see.erase("body_contact");
        grains_see.erase("body_k_n");
        kept.push_back(grains_see);
      }
      inputs.insert("walls", kept);
    }
    if (const toml::node* n = root.at_path("grains.bed").node()) inputs.insert("bed", *n);
    if (const toml::array* list = root.at_path("grains.list").as_array()) {
      toml::array with_bed;  // the listed grains the bed settles around
      for (const toml::node& e : *list)
        if (const toml::table* t = e.as_table(); t && (*t)["with_bed"].value_or(false))
          with_bed.push_back(*t);
      if (!with_bed.empty()) inputs.insert("with_bed", with_bed);
    }
    if (const toml::node* n = root.at_path("simulation.gravity").node())
      inputs.insert("gravity", *n);
    if (const toml::table* n = root["periodic"].as_table()) {
      toml::table box = *n;
      box.erase("follow");  // (where the box moves during the run is no input of the bed)
      box.erase("fresh_bed");
      inputs.insert("periodic", box);
    }
    clear_inline(inputs);
    std::ostringstream text;
    text << inputs;
    s.bed_inputs = text.str();
  }
  s.bed_inputs += mesh_fingerprint(s.walls);
  return s;
}

}  // namespace regolith
