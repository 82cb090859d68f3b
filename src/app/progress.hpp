// Progress of a long run: a line rewritten in place on a terminal (steps/s, simulated time,
// ETA), a plain line every 5% otherwise (CI logs).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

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

}  // namespace regolith
