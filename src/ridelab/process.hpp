#pragma once
// Child processes (gnuplot) that can neither hang ridelab nor outlive it: each runs in a
// process group of its own, is waited for at most a bounded time and killed after it, and is
// killed at once when ridelab is interrupted.
#include <string>
#include <vector>

namespace ridelab {

struct ChildResult {
  enum class Outcome { exited, signalled, timed_out, not_started };
  Outcome outcome = Outcome::not_started;
  int code = 0;     ///< exit code (exited) or signal (signalled)
  std::string why;  ///< for a person, when the child did not exit with 0
  bool ok() const noexcept { return outcome == Outcome::exited && code == 0; }
};

/// The full path of `program` found on PATH (or `program` itself when it holds a '/' and is
/// executable), or "" when there is none.
std::string find_on_path(const std::string& program);

/// The bound on a child's run time: RIDELAB_CHILD_TIMEOUT_S when set to a positive number,
/// else 120 s.
double child_timeout_s();

/// Runs `argv` (argv[0] looked up on PATH) in the folder `cwd`, with stdin from /dev/null and
/// stdout and stderr into the file `log` (`cwd`, `log` and the program as ridelab's own working
/// directory resolves them, before the child changes into `cwd`; further arguments are the
/// child's, relative to `cwd`), waiting at most `timeout_s` seconds; a child still
/// running then is killed (its whole process group). When ridelab is interrupted meanwhile,
/// the child is killed and Interrupted is thrown.
ChildResult run_child(const std::vector<std::string>& argv, const std::string& cwd,
                      const std::string& log, double timeout_s);

}  // namespace ridelab
