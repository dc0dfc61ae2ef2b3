#pragma once
// One error type for a bad value of one field of a configuration struct (a vehicle parameter, a
// gain, a road dimension, a metric limit). The domain's validate() functions throw it with the
// field named as a scenario file spells the key, relative to its table ("time_constant_s", "kp",
// "height_m", "grms_band_hz"), and the rest of the message apart. A reader that knows where the
// key was written (scenario.cpp's TableReader) turns it into "file:line: table.key: message" by
// reading field(): no field name is ever recovered by parsing message text.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace ridelab {

class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string message)
      : std::invalid_argument(field + ": " + message),
        field_(std::move(field)),
        message_(std::move(message)) {}

  /// The key the error is about, as a scenario spells it, without its table.
  const std::string& field() const noexcept { return field_; }
  /// What is wrong with it ("must be >= 0, got -1"); what() is "field: message".
  const std::string& message() const noexcept { return message_; }

 private:
  std::string field_;
  std::string message_;
};

/// A number as input-error messages show it: printf's %.6g ("-1", "0.0001", "1e+300", "nan"),
/// never std::to_string's six fixed decimals or a 300-digit expansion.
inline std::string shown_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace ridelab
