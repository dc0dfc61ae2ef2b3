#pragma once
// Runs the ridelab executable as a user would: arguments, stdin, exit code, stdout, stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/paths.hpp"

namespace ridelab::test {

struct Result {
  int code;
  std::string out, err;
};

inline Result run(const std::string& args, const std::string& stdin_text = "",
                  const std::string& env = "") {
  // unique per process and call: ctest runs tests in parallel
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(counter++);
  const std::string in = (dir / ("ridelab_cli_in_" + tag + ".txt")).string();
  const std::string err = (dir / ("ridelab_cli_err_" + tag + ".txt")).string();
  std::ofstream(in) << stdin_text;
  const std::string cmd = "cd " + source_path("") + " && " + (env.empty() ? "" : env + " ") +
                          ridelab_binary() + " " + args + " < " + in + " 2> " + err;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0)
    out.append(buf, n);
  const int status = pclose(p);
  std::stringstream e;
  e << std::ifstream(err).rdbuf();
  std::filesystem::remove(in);
  std::filesystem::remove(err);
  return {WEXITSTATUS(status), out, e.str()};
}

inline std::string write_temp(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / (std::to_string(getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

}  // namespace ridelab::test
