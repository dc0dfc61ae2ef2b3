#pragma once
// The field checks the road kinds' validate() functions share, and the number format of the
// road's messages (internal to road/). Each check throws FieldError with the field as a
// scenario's [road] spells it; each message shows the value it got.
#include <cmath>
#include <sstream>
#include <string>

#include "ridelab/field_error.hpp"

namespace ridelab::road::detail {

/// A number in the road's messages: 9 significant digits (the table reader's and check_covers').
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

inline void require_finite(const char* field, double v) {
  if (!std::isfinite(v)) throw FieldError(field, "must be a finite number, got " + shown_number(v));
}
inline void require_positive(const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0)) throw FieldError(field, "must be > 0, got " + shown_number(v));
}
inline void require_non_negative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0) throw FieldError(field, "must be >= 0, got " + shown_number(v));
}
// an edge of a shape `length` long: > 0 and at most half of it
inline void require_edge(const char* field, double v, double length) {
  if (!std::isfinite(v) || !(v > 0) || 2 * v > length)
    throw FieldError(field, "must be > 0 and at most half of length_m (" + shown_number(length) +
                                "), got " + shown_number(v));
}

}  // namespace ridelab::road::detail
