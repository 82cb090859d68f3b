// Checkpoints: the full state of a run, enough for a restart that is bit-identical to an
// uninterrupted run (same thread count). A checkpoint is written to a temporary file, synced
// and renamed over the old one, so a crash never leaves a half-written checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granular/contact_law.hpp"
#include "granular/particles.hpp"

namespace regolith {

struct CheckpointState {
  double time = 0;  // s
  std::int64_t step = 0;
  std::string scenario_toml;  // the resolved scenario the state belongs to
  int threads = 1;            // thread count the run used (bit identity needs the same)

  Particles particles;  // every field, including force and torque of the last force pass

  // Neighbour list with contact history: CSR rows by owner grain.
  double skin = 0;                       // m
  double last_rebuild_time = 0;          // s, walls' reference for the skin criterion
  std::vector<Vec3> reference_position;  // (n,3) m, positions at the last rebuild
  std::vector<std::uint32_t> row_start;  // (n+1)
  std::vector<std::uint32_t> partner;    // (pairs)
  std::vector<ContactHistory> history;   // (pairs)

  // Grain-wall candidate lists with their history, one per wall.
  struct WallContacts {
    std::string wall_name;
    std::vector<std::uint32_t> grain;     // (k) grain slot
    std::vector<ContactHistory> history;  // (k)
  };
  std::vector<WallContacts> walls;

  // Named extra arrays for later stages (rigid bodies, sensors): flat doubles.
  std::map<std::string, std::vector<double>> extra;
};

// Writes atomically (DIR/name.tmp -> fsync -> rename). Throws std::runtime_error on I/O failure.
void write_checkpoint(const std::filesystem::path& path, const CheckpointState& state);
// Reads a checkpoint; a missing, truncated or foreign file raises InputError naming the file.
CheckpointState read_checkpoint(const std::filesystem::path& path);

}  // namespace regolith
