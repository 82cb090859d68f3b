// Wall-clock time spent in each stage of a step, printed by `--profile` and by the benchmark.
#pragma once

#include <array>
#include <chrono>
#include <string_view>

namespace regolith {

enum class Stage {
  kIntegrate,
  kBodies,
  kWalls,
  kNeighbour,
  kContacts,
  kWallContacts,
  kMeshContacts,
  kOutput,
  kCount
};

inline constexpr std::array<std::string_view, static_cast<int>(Stage::kCount)> kStageNames = {
    "integrate", "bodies",        "walls",         "neighbour",
    "contacts",  "wall_contacts", "mesh_contacts", "output"};

class Profile {
 public:
  using Clock = std::chrono::steady_clock;
  void add(Stage s, Clock::duration d) {
    seconds_[static_cast<int>(s)] += std::chrono::duration<double>(d).count();
  }
  double seconds(Stage s) const { return seconds_[static_cast<int>(s)]; }
  double total() const {
    double t = 0;
    for (double x : seconds_) t += x;
    return t;
  }
  void reset() { seconds_.fill(0.0); }

 private:
  std::array<double, static_cast<int>(Stage::kCount)> seconds_{};
};

// Times one scope into a stage of a profile.
class ScopedStage {
 public:
  ScopedStage(Profile& p, Stage s) : p_(p), s_(s), t0_(Profile::Clock::now()) {}
  ~ScopedStage() { p_.add(s_, Profile::Clock::now() - t0_); }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  Profile& p_;
  Stage s_;
  Profile::Clock::time_point t0_;
};

}  // namespace regolith
