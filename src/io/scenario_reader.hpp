// The scenario reader: a TOML file (with --set overrides) into the plain structs of
// src/model/scenario.hpp, validated once, every error naming the file, key and value.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "model/scenario.hpp"

namespace regolith {

// Reads and validates a scenario; `overrides` are "key=value" strings from --set.
// Throws InputError naming the file, key and value.
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides);

// Where material presets live: the scenario's folder, then the installed/source assets folder.
std::filesystem::path find_asset(const std::filesystem::path& relative,
                                 const std::filesystem::path& scenario_dir);

}  // namespace regolith
