// Each part is hashed from the values the run uses: the grains as the set-up made them (in
// ascending id order), the materials with their presets expanded, the derived k_n and dt, the
// bodies' mass properties, the meshes' vertices and the body presets' files; and, for what the
// model keeps in many structs (walls and their motion, bodies, joints, sub-models and pair
// overrides), the TOML tables of the resolved scenario, which the reader turned into those structs.
#include "sim/scenario_fingerprint.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "io/toml_writer.hpp"
#include "walls/mesh_contact.hpp"

namespace regolith {

const char* const kFingerprintParts[10] = {
    "grain radii", "grain masses", "grain materials", "materials", "contact law",
    "walls",       "bodies",       "joints",          "gravity",   "time step"};

namespace {

// FNV-1a, 64 bit (Fowler, Noll and Vo; http://www.isthe.com/chongo/tech/comp/fnv/): a fast hash
// with no claim against deliberate collisions, which a scenario does not attempt.
class Hash {
 public:
  void bytes(const void* data, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h_ = (h_ ^ b[k]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& x) {
    bytes(&x, sizeof x);
  }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

// A table or array of the resolved scenario as canonical text ("" if absent).
std::string toml_text(const toml::table& root, const char* key) {
  const toml::node* n = root.get(key);
  if (n == nullptr) return "";
  std::ostringstream s;
  if (const toml::table* t = n->as_table())
    s << *t;
  else if (const toml::array* a = n->as_array())
    s << *a;
  else
    s << key;
  return s.str();
}

}  // namespace

void ScenarioFingerprint::serialize(StateArchive& ar) {
  if (!ar.reading()) {
    for (auto& [part, hash] : parts) ar.field(part.c_str(), hash);
    return;
  }
  parts.clear();
  for (const char* part : kFingerprintParts)
    if (ar.has(part)) {
      std::string hash;
      ar.field(part, hash);
      parts.emplace_back(part, hash);
    }
}

ScenarioFingerprint scenario_fingerprint(const Scenario& s, const Particles& g,
                                         const DerivedTimestep& d) {
  toml::table root;
  try {
    root = toml::parse(s.resolved_toml);
    clear_inline(root);  // (the resolved scenario writes no inline tables)
  } catch (const toml::parse_error&) {
    // the resolved scenario is printed by the reader and parses; if not, only the model's
    // values below count
  }
  std::vector<std::size_t> by_id(g.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t(0));
  std::sort(by_id.begin(), by_id.end(),
            [&](std::size_t a, std::size_t b) { return g.id[a] < g.id[b]; });

  Hash radii, masses, materials_of_grains;
  for (std::size_t i : by_id) {
    for (Hash* h : {&radii, &masses, &materials_of_grains}) h->value(g.id[i]);
    radii.value(g.radius[i]);
    masses.value(g.mass[i]);
    materials_of_grains.value(g.material[i]);
  }
  Hash materials;
  for (const Material& m : s.materials) {
    materials.text(m.name);
    for (double x :
         {m.density, m.restitution_normal, m.restitution_tangential, m.friction_static,
          m.friction_rolling, m.friction_twisting, m.restitution_rolling, m.restitution_twisting,
          m.youngs_modulus, m.poisson_ratio, m.cohesion, m.cohesion_range})
      materials.value(x);
  }
  Hash contact;
  contact.value(d.k_n);
  // k_n counts as derived (above): "auto" and the number the resolved scenario writes are one
  if (toml::table* c = root["contact"].as_table()) c->erase("k_n");
  contact.text(toml_text(root, "contact"));
  Hash walls;
  walls.text(toml_text(root, "walls"));
  walls.text(toml_text(root, "periodic"));  // the box's faces bound the grains as walls do
  // the body presets' walls are in no table of the scenario, only the presets' names are
  if (!s.body_presets.empty()) walls.text(s.body_presets);
  for (const Wall& w : s.walls)
    if (w.shape == WallShape::kMesh) {  // the file's content, not only its name
      walls.bytes(w.mesh->mesh.vertices.data(), w.mesh->mesh.vertices.size() * sizeof(Vec3));
      walls.bytes(w.mesh->mesh.triangles.data(),
                  w.mesh->mesh.triangles.size() * sizeof(w.mesh->mesh.triangles[0]));
    }
  Hash bodies;
  bodies.text(toml_text(root, "bodies"));
  bodies.value(s.body_collisions);
  for (const BodySpec& b : s.bodies) {
    bodies.value(b.mass);
    bodies.bytes(b.inertia.data(), 9 * sizeof(double));
  }
  Hash joints;
  joints.text(toml_text(root, "joints"));
  Hash gravity;
  gravity.bytes(s.gravity.data(), 3 * sizeof(double));
  Hash step;
  step.value(d.dt);

  ScenarioFingerprint f;
  const Hash* hashes[10] = {
      &radii,   &masses, &materials_of_grains, &materials, &contact, &walls, &bodies, &joints,
      &gravity, &step};
  for (int k = 0; k < 10; ++k) f.parts.emplace_back(kFingerprintParts[k], hashes[k]->hex());
  return f;
}

std::vector<std::string> fingerprint_differences(const ScenarioFingerprint& recorded,
                                                 const ScenarioFingerprint& now) {
  std::vector<std::string> differ;
  for (const auto& [part, hash] : now.parts)
    for (const auto& [old_part, old_hash] : recorded.parts)
      if (old_part == part && old_hash != hash) differ.push_back(part);
  return differ;
}

}  // namespace regolith
