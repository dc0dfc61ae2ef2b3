#pragma once
// A progress line on stderr for long commands (sweep, tune): on a terminal it is rewritten in
// place at most 5 times a second; into a file or pipe, a line at most every 2 s. The last
// update is always shown and ends the line.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace ridelab::cli {

class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(fileno(stderr)) != 0) {}
  void show(const std::string& text, bool last) {
    const auto now = std::chrono::steady_clock::now();
    if (!last && shown_ && now - when_ < std::chrono::milliseconds(tty_ ? 200 : 2000)) return;
    when_ = now;
    shown_ = true;
    if (tty_)
      std::fprintf(stderr, "\r%s      %s", text.c_str(), last ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
  }
  /// Seconds since construction.
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point when_{}, start_ = std::chrono::steady_clock::now();
};

}  // namespace ridelab::cli
