#include "granular/contact_law.hpp"

namespace regolith {

int find_sub_model(std::string_view stage, std::string_view name) {
  for (const auto& m : kSubModels)
    if (m.stage == stage && m.name == name) return m.value;
  return -1;
}

std::string sub_model_names(std::string_view stage) {
  std::string s;
  for (const auto& m : kSubModels) {
    if (m.stage != stage) continue;
    if (!s.empty()) s += ", ";
    s += m.name;
  }
  return s;
}

}  // namespace regolith
