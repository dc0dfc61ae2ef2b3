#include "ridelab/control/actuator.hpp"

namespace ridelab::control {

std::string Actuator::divergence_note(double) const {
  return "";
}

std::string column_label(const std::string& label) {
  return label.empty() ? "" : " (" + label + ")";
}

std::vector<model::SignalInfo> tracking_columns(const std::string& p, const std::string& label) {
  const std::string of = column_label(label);
  return {{p + "demand_N", "N", "force the controller demanded" + of},
          {p + "at_limit", "-", "1 where a limit kept the actuator from the demand" + of}};
}

}  // namespace ridelab::control
