#include <sstream>

#include "granular/contact_models/registry.hpp"

namespace regolith {

namespace {

template <class... Models>
void add_stage(ModelList<Models...>, std::vector<SubModelInfo>& out) {
  int k = 0;
  ((out.push_back({Models::stage, Models::name, Models::summary, k++,
                   std::vector<ParamSpec>(Models::params.begin(), Models::params.end())})),
   ...);
}

void add_params(const SubModelInfo& m, std::vector<ParamSpec>& out) {
  for (const ParamSpec& p : m.params) {
    bool seen = false;
    for (const ParamSpec& q : out) seen = seen || q.key == p.key;
    if (!seen) out.push_back(p);
  }
}

}  // namespace

void serialize_history(StateArchive& ar, std::vector<ContactHistory>& history, std::size_t block) {
  ArchiveGroup g(ar, "history");
  std::vector<Vec3> tangential, rolling;
  std::vector<double> twisting, closing;
  if (!ar.reading()) {
    for (const ContactHistory& h : history) {
      tangential.push_back(h.tangential_spring);
      rolling.push_back(h.rolling_spring);
      twisting.push_back(h.twisting_spring);
      closing.push_back(h.closing_speed);
    }
  }
  ar.field("tangential_spring", tangential, "m", block);
  ar.field("rolling_spring", rolling, "m", block);
  ar.field("twisting_spring", twisting, "rad", block);
  // NaN for a contact that has not had a step yet
  ar.field("closing_speed", closing, "m/s", block);
  if (!ar.reading()) return;
  const std::size_t k = tangential.size();
  if (rolling.size() != k || twisting.size() != k || closing.size() != k)
    ar.fail("the history fields differ in length");
  history.resize(k);
  for (std::size_t i = 0; i < k; ++i)
    history[i] = {tangential[i], rolling[i], twisting[i], closing[i]};
}

const std::vector<SubModelInfo>& registered_sub_models() {
  static const std::vector<SubModelInfo> all = [] {
    std::vector<SubModelInfo> v;
    add_stage(NormalModels{}, v);
    add_stage(TangentialModels{}, v);
    add_stage(RollingModels{}, v);
    add_stage(TwistingModels{}, v);
    add_stage(CohesionModels{}, v);
    return v;
  }();
  return all;
}

int find_sub_model(std::string_view stage, std::string_view name) {
  for (const auto& m : registered_sub_models())
    if (m.stage == stage && m.name == name) return m.value;
  return -1;
}

std::string sub_model_names(std::string_view stage) {
  std::string s;
  for (const auto& m : registered_sub_models()) {
    if (m.stage != stage) continue;
    if (!s.empty()) s += ", ";
    s += m.name;
  }
  return s;
}

std::vector<ParamSpec> material_params_of(const ContactModelChoice& c) {
  const std::pair<std::string_view, int> chosen[] = {{"normal", int(c.normal)},
                                                     {"tangential", int(c.tangential)},
                                                     {"rolling", int(c.rolling)},
                                                     {"twisting", int(c.twisting)},
                                                     {"cohesion", int(c.cohesion)}};
  std::vector<ParamSpec> out;
  for (const auto& m : registered_sub_models())
    for (const auto& [stage, value] : chosen)
      if (m.stage == stage && m.value == value) add_params(m, out);
  return out;
}

std::vector<ParamSpec> all_material_params() {
  std::vector<ParamSpec> out;
  for (const auto& m : registered_sub_models()) add_params(m, out);
  return out;
}

std::string sub_model_table() {
  std::ostringstream o;
  o << "| stage | name | what it is | material keys it reads |\n|---|---|---|---|\n";
  for (const SubModelInfo& m : registered_sub_models()) {
    o << "| `" << m.stage << "` | `" << m.name << "` | " << m.summary << " | ";
    for (std::size_t k = 0; k < m.params.size(); ++k)
      o << (k ? ", " : "") << "`" << m.params[k].key << "` (" << m.params[k].unit << ")";
    o << " |\n";
  }
  return o.str();
}

}  // namespace regolith
