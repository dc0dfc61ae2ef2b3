#include "ridelab/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "ridelab/interrupt.hpp"

namespace ridelab {
namespace {

bool executable(const std::string& p) {
  return access(p.c_str(), X_OK) == 0;
}

void kill_group(pid_t pid) {
  kill(-pid, SIGKILL);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

std::string find_on_path(const std::string& program) {
  if (program.empty()) return "";
  if (program.find('/') != std::string::npos) return executable(program) ? program : "";
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t b = 0; b <= dirs.size();) {
    std::size_t e = dirs.find(':', b);
    if (e == std::string::npos) e = dirs.size();
    const std::string dir = e > b ? dirs.substr(b, e - b) : ".";
    const std::string candidate = dir + "/" + program;
    if (executable(candidate)) return candidate;
    b = e + 1;
  }
  return "";
}

double child_timeout_s() {
  if (const char* v = std::getenv("RIDELAB_CHILD_TIMEOUT_S")) {
    char* end = nullptr;
    const double t = std::strtod(v, &end);
    if (end != v && *end == '\0' && t > 0 && t < 1e6) return t;
  }
  return 120.0;
}

ChildResult run_child(const std::vector<std::string>& argv, const std::string& cwd,
                      const std::string& log, double timeout_s) {
  ChildResult r;
  if (argv.empty()) {
    r.why = "no program to run";
    return r;
  }
  const std::string found = find_on_path(argv[0]);
  if (found.empty()) {
    r.why = argv[0] + " is not on PATH";
    return r;
  }
  // everything the child needs, prepared before fork (the child only calls
  // async-signal-safe functions); the folder and the log absolute, since the child opens the log
  // after its chdir (a relative one would be looked for inside the folder, and not be found)
  std::error_code ec;
  const std::string dir =
      cwd.empty() ? std::string(".") : std::filesystem::absolute(cwd, ec).string();
  const std::string log_path = std::filesystem::absolute(log, ec).string();
  const std::string exe = std::filesystem::absolute(found, ec).string();  // PATH may hold "."
  if (ec) {
    r.why = "cannot resolve the paths of " + argv[0] + ": " + ec.message();
    return r;
  }
  std::vector<char*> args;
  for (const auto& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    r.why = "cannot start " + argv[0];
    return r;
  }
  if (pid == 0) {
    setpgid(0, 0);  // Ctrl-C reaches ridelab, which stops the child itself
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    execv(exe.c_str(), args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent: no race with the child's own call
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  auto pause = std::chrono::microseconds(200);
  for (;;) {
    int status = 0;
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      if (WIFEXITED(status)) {
        r.outcome = ChildResult::Outcome::exited;
        r.code = WEXITSTATUS(status);
        if (r.code == 126)
          r.why = argv[0] + " could not be started in " + dir + " with its log " + log_path;
        else if (r.code == 127)
          r.why = argv[0] + " could not be run (" + exe + ")";
        else if (r.code != 0)
          r.why = argv[0] + " exited with code " + std::to_string(r.code);
      } else {
        r.outcome = ChildResult::Outcome::signalled;
        r.code = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        r.why = argv[0] + " was killed by signal " + std::to_string(r.code);
      }
      return r;
    }
    if (interrupted()) {
      kill_group(pid);
      throw_if_interrupted();
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill_group(pid);
      r.outcome = ChildResult::Outcome::timed_out;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6g", timeout_s);
      r.why = argv[0] + " did not finish within " + buf +
              " s and was stopped (RIDELAB_CHILD_TIMEOUT_S sets the bound)";
      return r;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
}

}  // namespace ridelab
