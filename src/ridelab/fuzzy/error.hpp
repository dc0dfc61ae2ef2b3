#pragma once
// Errors of the fuzzy layer: bad .fis files, invalid FIS definitions, bad options.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace ridelab::fuzzy {

/// A FIS that cannot be built or read. `file` and `line` are empty/0 when unknown
/// (for instance a FIS built in code). what() is "file:line: message".
class FisError : public std::runtime_error {
 public:
  FisError(std::string message, std::string file = {}, std::size_t line = 0)
      : std::runtime_error(format(message, file, line)),
        message_(std::move(message)),
        file_(std::move(file)),
        line_(line) {}

  const std::string& message() const noexcept { return message_; }
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  static std::string format(const std::string& message, const std::string& file, std::size_t line) {
    std::string s;
    if (!file.empty()) s += file + ":";
    if (line > 0) s += std::to_string(line) + ":";
    if (!s.empty()) s += " ";
    return s + message;
  }
  std::string message_;
  std::string file_;
  std::size_t line_;
};

}  // namespace ridelab::fuzzy
