// SIGINT and SIGTERM as a request to stop: the handler only records the signal; the work
// checks it at its next sample, case or replicate (ThrowIfInterrupted), unwinds, and every
// temporary output file is removed on the way out (OutputFiles). Later signals change
// nothing (SIGKILL still ends the process at once, leaving its temporaries).
#pragma once

#include <stdexcept>
#include <string>

namespace pmbc::io {

//! The work stopped on a signal. The command line exits with 128 + signal() (130 for
//! SIGINT, 143 for SIGTERM, 129 for SIGHUP).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  [[nodiscard]] int signal() const { return signal_; }

 private:
  int signal_;
};

//! Installs the handler of SIGINT, SIGTERM and SIGHUP (once per process; later calls do
//! nothing). Only a command whose work calls ThrowIfInterrupted installs it: any other is
//! ended by the signal at once (and has no temporary open while it computes).
void InstallInterruptHandlers();

//! Ignores SIGPIPE, so that writing to a closed pipe fails (EPIPE) as a write error, exit 1,
//! with the temporaries removed, instead of ending the process.
void IgnoreSigpipe();

//! The signal received and not yet acted on, or 0.
[[nodiscard]] int PendingSignal();

//! Throws Interrupted when a signal is pending.
void ThrowIfInterrupted();

//! Clears a pending signal (tests).
void ClearPendingSignal();

}  // namespace pmbc::io
