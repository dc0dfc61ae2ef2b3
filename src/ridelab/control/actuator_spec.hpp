#pragma once
// The actuator kinds, registered once, here: their specs as one variant, their names (checked
// against the variant at compile time), and the one factory that builds an Actuator
// (actuator.hpp) from a spec. A kind is its own file pair (its spec with validate() and
// summary(), its Actuator class, its make_actuator overload), its include, alternative and name
// below, and its reader in scenario/actuator_kinds.cpp (which does not compile without one).
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "ridelab/control/actuator.hpp"
#include "ridelab/control/ideal_actuator.hpp"
#include "ridelab/control/mr_damper.hpp"
#include "ridelab/control/piezo.hpp"
#include "ridelab/control/semi_active.hpp"

namespace ridelab::control {

/// A kind with its parameters, in the order of actuator_kinds().
using ActuatorKind = std::variant<IdealActuatorSpec, SemiActiveSpec, PiezoSpec, MrDamperSpec>;
namespace detail {
/// The kinds' names, in ActuatorKind's order: a kind added to the variant without its name
/// does not compile (KindNames, kind_names.hpp).
inline constexpr const char* kActuatorKinds[] = {"ideal", "semi_active", "piezo", "mr_damper"};
}  // namespace detail
/// "ideal", "semi_active", "piezo", "mr_damper".
const std::vector<std::string>& actuator_kinds();
/// The kind's name, one of actuator_kinds().
std::string to_string(const ActuatorKind& k);

/// An actuator: its kind and that kind's parameters only (an exact ideal one by default).
struct ActuatorSpec {
  ActuatorKind kind;

  ActuatorSpec() = default;
  /// From any kind's spec.
  template <typename K>
  requires(!std::is_same_v<std::remove_cvref_t<K>, ActuatorSpec> &&
           std::is_constructible_v<ActuatorKind, K&&>) ActuatorSpec(K&& k)
      : kind(std::forward<K>(k)) {}  // NOLINT: implicit, as the variant's

  /// A semi-active damper of range [c_min, c_max] with an optional lag (not validated here).
  static ActuatorSpec semi_active(double damping_min_N_s_per_m, double damping_max_N_s_per_m,
                                  double time_constant_s = 0.0);

  /// The kind's name (to_string(kind)).
  std::string name() const { return to_string(kind); }
  /// Throws FieldError naming the kind's field (its spec's validate()).
  void validate() const;
  /// An ideal force source without lag, rate limit or saturation: the plant gets the demand.
  bool ideal() const noexcept;
  /// One line on it for the report's assumptions (its spec's summary()).
  std::string summary() const;
  /// The kind's spec, or null when it is another kind.
  template <typename K>
  const K* get_if() const noexcept {
    return std::get_if<K>(&kind);
  }
};

/// The actuator of `s`'s kind, at rest. Throws FieldError as ActuatorSpec::validate().
std::unique_ptr<Actuator> make_actuator(const ActuatorSpec& s);

}  // namespace ridelab::control
