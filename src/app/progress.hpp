// Progress of a long run: a line rewritten in place on a terminal (steps/s, simulated time,
// ETA), a plain line every 5% otherwise (CI logs).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "sim/setup.hpp"

namespace regolith {

class ProgressLine {
 public:
  ProgressLine(std::string label, double total_time_s, double interval_s);
  // `grains` for the particle-steps/s figure.
  void update(double sim_time, long long step, std::size_t grains, const std::string& extra = "");
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  double total_, interval_;
  bool tty_;
  Clock::time_point start_, last_;
  long long start_step_ = -1;
  int last_percent_ = -1;
  bool printed_ = false;
};

// The progress of settling a bed, unloading and relaxing it (build_setup's SettleProgress): one
// line each, its percentage of that phase's time bound (grains.bed.settle.time_max, the
// unloading's duration, relax_time_max).
class BedProgress {
 public:
  explicit BedProgress(const BedSpec& bed);
  void update(SettlePhase phase, double t, double bound, long long step, double ke_per_grain,
              double target);
  void finish() { line_.finish(); }

 private:
  ProgressLine line_;
  SettlePhase phase_ = SettlePhase::kSettling;
  std::size_t grains_;
};

}  // namespace regolith
