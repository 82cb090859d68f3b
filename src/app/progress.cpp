#include "app/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <sstream>

namespace regolith {

ProgressLine::ProgressLine(std::string label, double total, double interval)
    : label_(std::move(label)),
      total_(total),
      interval_(interval),
      tty_(isatty(fileno(stderr)) != 0),
      start_(Clock::now()),
      last_(start_) {}

void ProgressLine::update(double t, long long step, std::size_t grains, const std::string& extra) {
  const auto now = Clock::now();
  if (start_step_ < 0) start_step_ = step;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ > 0 ? std::min(1.0, t / total_) : 1.0;
  const int percent = static_cast<int>(std::floor(100 * frac));
  if (tty_) {
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  } else if (percent / 5 == last_percent_ / 5) {
    return;
  }
  last_ = now;
  last_percent_ = percent;
  const double sps = elapsed > 0 ? (step - start_step_) / elapsed : 0;
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  std::fprintf(
      stderr,
      "%s%s %3d%%  t = %.4g s  step %lld  %.0f steps/s  %.3g particle-steps/s  ETA %.0f s  %s%s",
      tty_ ? "\r" : "", label_.c_str(), percent, t, step, sps, sps * grains, eta, extra.c_str(),
      tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void ProgressLine::finish() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
}

BedProgress::BedProgress(const BedSpec& bed)
    : line_("settling bed", bed.settle_time_max, 2.0), grains_(bed.count) {}

void BedProgress::update(SettlePhase phase, double t, double bound, long long step,
                         double ke_per_grain, double target) {
  if (phase != phase_) {  // the settled bed's unloading or its relaxation has begun
    line_.finish();
    line_ = ProgressLine(phase == SettlePhase::kUnloading ? "unloading bed" : "relaxing bed", bound,
                         2.0);
    phase_ = phase;
  }
  std::ostringstream e;
  e.precision(3);
  e << "KE/grain " << ke_per_grain << " J (target " << target << ")";
  line_.update(t, step, grains_, e.str());
}

}  // namespace regolith
