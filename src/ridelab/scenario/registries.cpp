#include "ridelab/scenario/registries.hpp"

#include "ridelab/control/actuator.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/controller_spec.hpp"

namespace ridelab::scenario {

const std::vector<KindFamily>& kind_families() {
  static const std::vector<KindFamily> f = {
      {"vehicle", "[vehicle] model", &model::vehicle_kinds()},
      {"road", "[road] kind", &road::profile_kinds()},
      {"controller", "[[controllers]] kind", &controller_kinds()},
      {"actuator", "[actuator] kind", &control::actuator_kinds()},
  };
  return f;
}

}  // namespace ridelab::scenario
