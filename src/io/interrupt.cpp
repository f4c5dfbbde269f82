#include "io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>

namespace pmbc::io {
namespace {

volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_installed{false};

// Only records the signal (the first one: a signal sent to the process and to its group, as
// timeout(1) and job control do, arrives twice and must not end the process half-way).
extern "C" void OnSignal(int signal) {
  if (g_signal == 0) g_signal = signal;
}

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") +
                         (signal == SIGINT    ? "SIGINT"
                          : signal == SIGTERM ? "SIGTERM"
                                              : "signal " + std::to_string(signal)) +
                         "; the work stopped at its next step and removed its temporary files"),
      signal_(signal) {}

void InstallInterruptHandlers() {
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking read returns EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int PendingSignal() { return static_cast<int>(g_signal); }

void ThrowIfInterrupted() {
  const int signal = PendingSignal();
  if (signal != 0) throw Interrupted(signal);
}

void ClearPendingSignal() { g_signal = 0; }

}  // namespace pmbc::io
