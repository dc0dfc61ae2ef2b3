#include "ridelab/control/actuator_spec.hpp"

#include "ridelab/kind_names.hpp"

#include <iterator>

namespace ridelab::control {

namespace {
const KindNames<ActuatorKind>& names() {
  static const KindNames<ActuatorKind> n(detail::kActuatorKinds);
  return n;
}
}  // namespace

const std::vector<std::string>& actuator_kinds() {
  return names().names();
}

std::string to_string(const ActuatorKind& k) {
  return names().of(k);
}

ActuatorSpec ActuatorSpec::semi_active(double c_min, double c_max, double tau) {
  return SemiActiveSpec{c_min, c_max, tau};
}

void ActuatorSpec::validate() const {
  std::visit([](const auto& k) { k.validate(); }, kind);
}

bool ActuatorSpec::ideal() const noexcept {
  const auto* i = get_if<IdealActuatorSpec>();
  return i && i->exact();
}

std::string ActuatorSpec::summary() const {
  return std::visit([](const auto& k) { return k.summary(); }, kind);
}

std::unique_ptr<Actuator> make_actuator(const ActuatorSpec& s) {
  return std::visit(
      [](const auto& k) {
        // each kind's own overload, beside its class: the build fails without one (rather
        // than convert the kind back to an ActuatorSpec and come here again)
        std::unique_ptr<Actuator> (*make)(const std::decay_t<decltype(k)>&) = &make_actuator;
        return make(k);
      },
      s.kind);
}

}  // namespace ridelab::control
