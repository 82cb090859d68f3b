// The number of threads a step runs on, chosen from the machine's measured speed.
//
// Two threads on two cores beside one other busy process get about 4/3 of a core between them,
// and every wait at the end of a parallel loop may wait for a thread the machine has set aside:
// measured on the 2e4-grain bench bed, such a run went at 0.89x the speed of the same run on one
// thread (tests/bench/README.md, round 6). Results do not depend on the thread count, so a run may
// change it at any step: every `period` steps the governor times `window` steps on each candidate
// count (the user's count, half of it, ..., 1) and runs on the fastest until the next probe.
// On a machine to itself the user's count wins and probing costs the few slower windows.
#pragma once

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace regolith {

class ThreadGovernor {
 public:
  struct Config {
    int max_threads = 1;
    bool adapt = false;
    std::int64_t first_probe = 500;  // steps before the first probe
    std::int64_t period = 4000;      // steps from one probe to the next
    std::int64_t window = 100;       // steps timed on each candidate count
    double keep_margin = 0.03;       // the running count stays unless another is 3% faster
  };

  ThreadGovernor() : ThreadGovernor(Config()) {}
  explicit ThreadGovernor(const Config& c) : config_(c) {
    config_.max_threads = std::max(1, config_.max_threads);
    for (int t = config_.max_threads; t >= 1; t /= 2) candidates_.push_back(t);
    if (candidates_.back() != 1) candidates_.push_back(1);
    steps_on_.assign(std::size_t(config_.max_threads) + 1, 0);
    current_ = config_.max_threads;
    countdown_ = config_.first_probe;
  }

  // Threads for the coming step.
  int threads() const { return probing_ >= 0 ? candidates_[std::size_t(probing_)] : current_; }

  // The wall time (s) of the step just run on threads() threads.
  void after_step(double seconds) {
    ++steps_on_[std::size_t(threads())];
    if (!config_.adapt || candidates_.size() < 2) return;
    if (probing_ < 0) {
      if (--countdown_ > 0) return;
      probing_ = 0;
      window_left_ = config_.window;
      times_.assign(candidates_.size(), 0.0);
      return;
    }
    times_[std::size_t(probing_)] += seconds;
    if (--window_left_ > 0) return;
    if (++probing_ < int(candidates_.size())) {
      window_left_ = config_.window;
      return;
    }
    // the fastest count, the running one unless another beats it by the margin
    std::size_t best = 0, running = 0;
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      if (times_[k] < times_[best]) best = k;
      if (candidates_[k] == current_) running = k;
    }
    if (times_[best] < (1.0 - config_.keep_margin) * times_[running]) current_ = candidates_[best];
    probing_ = -1;
    countdown_ = config_.period;
  }

  // Steps run on each thread count t (index t), for the run's report.
  const std::vector<std::int64_t>& steps_on() const { return steps_on_; }
  int max_threads() const { return config_.max_threads; }
  bool adapts() const { return config_.adapt && candidates_.size() > 1; }

  // e.g. "threads: 2 for 96.1% of 12000 steps, 1 for 3.9% (adapted to the machine's load)"
  std::string report() const {
    std::int64_t total = 0;
    for (std::int64_t n : steps_on_) total += n;
    std::ostringstream s;
    s.precision(3);
    s << "threads:";
    const char* sep = " ";
    for (int t = config_.max_threads; t >= 1 && total > 0; --t) {
      if (steps_on_[std::size_t(t)] == 0) continue;
      s << sep << t << " for " << 100.0 * double(steps_on_[std::size_t(t)]) / double(total) << "%";
      if (*sep == ' ') s << " of " << total << " steps";
      sep = ", ";
    }
    s << (adapts() ? " (adapted to the machine's load: simulation.adapt_threads)" : "");
    return s.str();
  }

 private:
  Config config_;
  std::vector<int> candidates_;  // descending
  std::vector<std::int64_t> steps_on_;
  std::vector<double> times_;  // s, per candidate, during a probe
  int current_ = 1;
  int probing_ = -1;  // candidate timed now, or -1
  std::int64_t countdown_ = 0, window_left_ = 0;
};

}  // namespace regolith
