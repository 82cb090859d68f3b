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

HistoryLayout history_layout(const ContactModelChoice& models) {
  bool keeps[4] = {};
  visit_model(TangentialModels{}, int(models.tangential),
              [&](auto m) { keeps[0] = decltype(m)::keeps_history; });
  visit_model(RollingModels{}, int(models.rolling),
              [&](auto m) { keeps[1] = decltype(m)::keeps_history; });
  visit_model(TwistingModels{}, int(models.twisting),
              [&](auto m) { keeps[2] = decltype(m)::keeps_history; });
  visit_model(NormalModels{}, int(models.normal),
              [&](auto m) { keeps[3] = decltype(m)::keeps_history; });
  return HistoryLayout::of(keeps[0], keeps[1], keeps[2], keeps[3]);
}

HistoryLayout history_layout(const std::vector<PairParams>& table) {
  if (table.empty()) return HistoryLayout{};
  HistoryLayout l = history_layout(table.front().models);
  for (const PairParams& p : table) l = l.merged(history_layout(p.models));
  return l;
}

std::string HistoryLayout::names() const {
  std::string s;
  const std::pair<int, const char*> q[] = {{tangential, "tangential_spring"},
                                           {rolling, "rolling_spring"},
                                           {twisting, "twisting_spring"},
                                           {closing, "closing_speed"}};
  for (const auto& [offset, name] : q)
    if (offset >= 0) s += (s.empty() ? "" : ", ") + std::string(name);
  return s.empty() ? "nothing" : s;
}

void HistoryStore::resize(std::size_t entries) {
  const std::size_t old = size();
  data_.resize(entries * std::size_t(layout_.stride));
  const ContactHistory fresh;
  for (std::size_t k = old; k < entries; ++k) store(k, fresh);
}

std::vector<ContactHistory> HistoryStore::all() const {
  std::vector<ContactHistory> out(size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = load(k);
  return out;
}

void HistoryStore::assign(const std::vector<ContactHistory>& all) {
  data_.assign(all.size() * std::size_t(layout_.stride), 0.0);
  for (std::size_t k = 0; k < all.size(); ++k) store(k, all[k]);
}

void HistoryStore::relayout(const HistoryLayout& layout) {
  if (layout == layout_) return;
  const std::vector<ContactHistory> entries = all();
  layout_ = layout;
  assign(entries);
}

void HistoryStore::serialize(StateArchive& ar) {
  ArchiveGroup g(ar, "history");
  if (ar.reading())
    layout_ = HistoryLayout::of(ar.has("tangential_spring"), ar.has("rolling_spring"),
                                ar.has("twisting_spring"), ar.has("closing_speed"));
  const std::size_t n = ar.reading() ? 0 : size();
  std::vector<Vec3> tangential, rolling;
  std::vector<double> twisting, closing;
  for (std::size_t k = 0; k < n; ++k) {
    const double* e = at(k);
    if (layout_.tangential >= 0) tangential.emplace_back(e + layout_.tangential);
    if (layout_.rolling >= 0) rolling.emplace_back(e + layout_.rolling);
    if (layout_.twisting >= 0) twisting.push_back(e[layout_.twisting]);
    if (layout_.closing >= 0) closing.push_back(e[layout_.closing]);
  }
  if (layout_.tangential >= 0) ar.field("tangential_spring", tangential, "m");
  if (layout_.rolling >= 0) ar.field("rolling_spring", rolling, "m");
  if (layout_.twisting >= 0) ar.field("twisting_spring", twisting, "rad");
  // NaN for a contact that has not had a step yet
  if (layout_.closing >= 0) ar.field("closing_speed", closing, "m/s");
  if (!ar.reading()) return;
  if (layout_.closing < 0) ar.fail("no closing_speed: every contact law keeps it");
  const std::size_t k = closing.size();
  if ((layout_.tangential >= 0 && tangential.size() != k) ||
      (layout_.rolling >= 0 && rolling.size() != k) ||
      (layout_.twisting >= 0 && twisting.size() != k))
    ar.fail("the history fields differ in length");
  data_.resize(k * std::size_t(layout_.stride));
  for (std::size_t i = 0; i < k; ++i) {
    double* e = at(i);
    if (layout_.tangential >= 0) std::copy_n(tangential[i].data(), 3, e + layout_.tangential);
    if (layout_.rolling >= 0) std::copy_n(rolling[i].data(), 3, e + layout_.rolling);
    if (layout_.twisting >= 0) e[layout_.twisting] = twisting[i];
    e[layout_.closing] = closing[i];
  }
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
