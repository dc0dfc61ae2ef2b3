#pragma once
// Runs the ridelab executable in a process group of its own, as a terminal does, so that a test
// can send it (and its children) a signal the way Ctrl-C does: to the whole group.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "support/paths.hpp"

namespace ridelab::test {

class Spawned {
 public:
  /// `args` after the executable, run by /bin/sh from the source folder with stdout and stderr
  /// into `log`; `env` is put in front (e.g. "PATH=/x:$PATH").
  Spawned(const std::string& args, const std::string& log, const std::string& env = "") {
    const std::string cmd = "cd " + source_path("") + " && " + (env.empty() ? "" : env + " ") +
                            "exec " + ridelab_binary() + " " + args + " > " + log + " 2>&1";
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    setpgid(pid_, pid_);
  }
  Spawned(const Spawned&) = delete;
  Spawned& operator=(const Spawned&) = delete;
  ~Spawned() {
    if (!done_) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// The process (ridelab itself once the shell has exec'd it).
  pid_t pid() const noexcept { return pid_; }
  /// Sends `signal` to the whole process group (Ctrl-C: SIGINT).
  void signal_group(int signal) const { kill(-pid_, signal); }
  /// The exit code, or -1 when it did not exit within `timeout_s` (it is then killed), or
  /// 1000 + the signal when a signal ended it.
  int wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
};

}  // namespace ridelab::test
