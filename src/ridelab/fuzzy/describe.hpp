#pragma once
// Human-readable descriptions of a FIS (`ridelab fis show`).
#include <string>

#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::fuzzy {

/// "if deflection is PM and velocity is PM and acceleration is not ZE then force is NS",
/// with Octave's hedges in words (somewhat, very, extremely, very very) and " (weight w)"
/// when the weight is not 1.
std::string rule_text(const Fis& fis, std::size_t rule_index);

/// Variables with ranges and terms, operators, and every rule as "R<n>: <rule_text>".
std::string describe(const Fis& fis);

}  // namespace ridelab::fuzzy
