#pragma once
// Stopping cleanly on SIGINT and SIGTERM. The handler only records the signal; the run loop and
// the batch workers poll it between ticks and runs, stop, and the command line reports what
// finished and exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM). Outputs
// are only ever renamed into place complete, so an interrupted run leaves no partial file
// under a final name.

#include <stdexcept>
#include <string>

namespace nsq::app {

/// Installs the SIGINT and SIGTERM handlers (once per process). A second signal of either kind
/// ends the process at once, as the default action would.
void install_interrupt_handlers();

/// The signal that asked the process to stop (SIGINT or SIGTERM), or 0. Async-signal-safe
/// to set, cheap to poll (one relaxed atomic load).
int interrupt_signal();

/// Records `signal` as if it had been received (tests; 0 clears it).
void set_interrupt_signal(int signal);

/// Thrown where a run notices the interrupt; the command line turns it into exit status
/// 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }
  /// 128 + signal.
  int exit_status() const { return 128 + signal_; }

 private:
  int signal_;
};

/// "SIGINT", "SIGTERM", or "signal N".
std::string signal_name(int signal);

/// Throws Interrupted when a signal has asked the process to stop.
inline void throw_if_interrupted() {
  if (const int signal = interrupt_signal()) throw Interrupted(signal);
}

}  // namespace nsq::app
