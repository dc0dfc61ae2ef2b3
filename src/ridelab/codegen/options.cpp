#include "ridelab/codegen/options.hpp"

#include <string>

#include "ridelab/fuzzy/error.hpp"

namespace ridelab::codegen {

std::string_view to_string(Scalar s) noexcept {
  switch (s) {
    case Scalar::double_:
      return "double";
    case Scalar::float_:
      return "float";
    case Scalar::q15:
      return "q15";
    case Scalar::q31:
      return "q31";
  }
  return "?";
}

Scalar scalar_from_string(std::string_view s, const Spelling& spelling) {
  for (Scalar k : {Scalar::double_, Scalar::float_, Scalar::q15, Scalar::q31})
    if (s == to_string(k)) return k;
  throw fuzzy::FisError("codegen: unknown " + spell(spelling, "scalar") + " '" + std::string(s) +
                        "'; expected double, float, q15 or q31");
}

}  // namespace ridelab::codegen
