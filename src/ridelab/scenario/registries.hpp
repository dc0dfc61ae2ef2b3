#pragma once
// The four families of kinds a scenario chooses from, each its own registry (kind_names.hpp):
// listed together for `ridelab scenario kinds`, Python's ridelab.kinds() and the test that
// every kind is documented and reachable.
#include <string>
#include <vector>

namespace ridelab::scenario {

struct KindFamily {
  std::string family;  ///< "vehicle", "road", "controller", "actuator"
  std::string key;     ///< the key that chooses it: "[vehicle] model", "[road] kind", ...
  const std::vector<std::string>* kinds;  ///< its registry's names, in its variant's order
};

/// vehicle (model::vehicle_kinds()), road (road::profile_kinds()), controller
/// (controller_kinds()), actuator (control::actuator_kinds()).
const std::vector<KindFamily>& kind_families();

}  // namespace ridelab::scenario
