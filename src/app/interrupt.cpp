#include "app/interrupt.hpp"

#include <csignal>
#include <cstdio>

namespace regolith {
namespace {

// Written by the handler, read by the run loop: the only object a signal handler may touch is a
// `volatile std::sig_atomic_t` (C++17 [support.signal]; lock-free atomics are allowed too).
volatile std::sig_atomic_t g_signal = 0;

struct sigaction g_previous_int, g_previous_term;

extern "C" void record_signal(int signal) {
  g_signal = signal;
}

void install(int signal, struct sigaction* previous) {
  sigaction(signal, nullptr, previous);
  // A shell starts a background job of a script with SIGINT ignored, so that Ctrl-C reaches only
  // the foreground; such a run keeps ignoring it (SIGTERM still stops it).
  if (signal == SIGINT && previous->sa_handler == SIG_IGN) return;
  struct sigaction a = {};
  a.sa_handler = record_signal;
  sigemptyset(&a.sa_mask);
  // SA_RESETHAND: the second signal gets the default action (the run dies at once).
  // SA_RESTART: a write interrupted by the signal carries on instead of failing with EINTR.
  a.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(signal, &a, nullptr);
}

}  // namespace

InterruptHandlers::InterruptHandlers() {
  g_signal = 0;
  install(SIGINT, &g_previous_int);
  install(SIGTERM, &g_previous_term);
}

InterruptHandlers::~InterruptHandlers() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int interrupt_signal() {
  return g_signal;
}

const char* signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
}

void report_interrupted_settling(const Interrupted& i) {
  if (i.saved.empty())
    std::fprintf(stderr,
                 "regolith: %s: stopped while the bed settled; nothing was written (a bed "
                 "without grains.bed.save cannot be resumed)\n",
                 signal_name(i.signal));
  else
    std::fprintf(stderr,
                 "regolith: %s: stopped while the bed settled; its state is saved in %s and the "
                 "same command goes on from there\n",
                 signal_name(i.signal), i.saved.c_str());
}

}  // namespace regolith
