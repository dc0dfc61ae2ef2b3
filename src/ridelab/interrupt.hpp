#pragma once
// Ctrl-C and SIGTERM: the command line installs a handler that only records the signal; long
// loops (the simulation loop, sweeps, tuning, a child process being waited for) poll it and
// stop by throwing Interrupted, so that every temporary result is removed on the way out and
// what was finished is kept. Exit codes follow the shell's convention: 128 + the signal.
#include <stdexcept>

namespace ridelab {

/// Thrown by a loop that saw an interrupt; caught once by the command line.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const noexcept { return signal_; }
  /// 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP.
  int exit_code() const noexcept { return 128 + signal_; }

 private:
  int signal_;
};

/// SIGINT, SIGTERM and SIGHUP set the interrupt flag (the handler does nothing else). A second
/// signal changes nothing; a third ends the process at once (an escape hatch).
void install_interrupt_handlers();
/// The same handlers, but a read blocked on a terminal or a pipe then returns (EINTR) instead of
/// waiting on: for a command that reads stdin (`fis eval`), so that Ctrl-C ends it at once. It
/// must treat a failed read as the end of its input and check the flag after it.
void interrupt_blocking_reads();
/// The signal received (SIGINT, SIGTERM), or 0. Async-signal-safe, lock-free.
int interrupt_signal() noexcept;
inline bool interrupted() noexcept {
  return interrupt_signal() != 0;
}
/// Records `signal` as if it had arrived (tests; and a handler).
void request_interrupt(int signal) noexcept;
/// Forgets a recorded interrupt (tests).
void clear_interrupt() noexcept;
/// Throws Interrupted when a signal was received.
inline void throw_if_interrupted() {
  if (const int s = interrupt_signal()) throw Interrupted(s);
}

}  // namespace ridelab
