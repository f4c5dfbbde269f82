#include "io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>

namespace pmbc::io {
namespace {

// Lock-free, so both safe in a signal handler and free of data races with the batch runner's
// worker threads, which read it.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<bool> g_installed{false};

// Only records the signal (the first one: a signal sent to the process and to its group, as
// timeout(1) and job control do, arrives twice and must not end the process half-way).
extern "C" void OnSignal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
}

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") +
                         (signal == SIGINT    ? "SIGINT"
                          : signal == SIGTERM ? "SIGTERM"
                          : signal == SIGHUP  ? "SIGHUP"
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
  sigaction(SIGHUP, &action, nullptr);
}

void IgnoreSigpipe() { std::signal(SIGPIPE, SIG_IGN); }

int PendingSignal() { return g_signal.load(); }

void ThrowIfInterrupted() {
  const int signal = PendingSignal();
  if (signal != 0) throw Interrupted(signal);
}

void ClearPendingSignal() { g_signal.store(0); }

}  // namespace pmbc::io
