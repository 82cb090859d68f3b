// Stopping a run cleanly on SIGINT (Ctrl-C) or SIGTERM (a batch system's kill): the handler
// only records the signal; the run loop asks once per step and then stops at the end of that
// step, writes its checkpoint and closes its files (README, "Interrupting and resuming").
#pragma once

#include "core/error.hpp"  // Interrupted

namespace regolith {

// Installs the handlers for SIGINT and SIGTERM while it lives and puts the previous ones back
// afterwards. A second signal of the same kind gets the default action, which ends the process
// at once: a user who presses Ctrl-C twice is not kept waiting for a checkpoint.
class InterruptHandlers {
 public:
  InterruptHandlers();
  ~InterruptHandlers();
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;
};

// The signal received since the handlers were installed (SIGINT or SIGTERM), or 0.
int interrupt_signal();

// "SIGINT" or "SIGTERM".
const char* signal_name(int signal);

// The message of a command stopped while its bed settled: where the settling was saved and that
// the same command goes on from there, or that nothing was saved (a bed without grains.bed.save).
void report_interrupted_settling(const Interrupted& i);

}  // namespace regolith
