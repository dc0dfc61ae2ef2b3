#pragma once
// Road profiles: the height W under the tyre and its rate dW/dt at time t. Spatial profiles
// (bump, pothole, CSV in x) are driven at a constant speed: x = v t, dW/dt = v dW/dx. Each kind
// is its own file pair (step.hpp, ..., table.hpp: spec, validate(), at()), gathered here.
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/bump.hpp"
#include "ridelab/road/iso8608_road.hpp"
#include "ridelab/road/pothole.hpp"
#include "ridelab/road/ramp.hpp"
#include "ridelab/road/sine.hpp"
#include "ridelab/road/speed_bump.hpp"
#include "ridelab/road/step.hpp"
#include "ridelab/road/table.hpp"

namespace ridelab::road {

using Profile = std::variant<Step, Ramp, Bump, Pothole, Sine, Table, SpeedBump, Iso8608Road>;

/// Throws std::invalid_argument naming the bad field (the kind's validate()).
void validate(const Profile& p);

model::RoadInput evaluate(const Profile& p, double t_s) noexcept;

/// check_covers()'s refusal: the [road] key at fault ("file", "length_m"), what is wrong, and
/// which end of a table is short. what() is "road.KEY: MESSAGE".
class CoverageError : public std::invalid_argument {
 public:
  CoverageError(std::string field, std::string message, bool at_start)
      : std::invalid_argument("road." + field + ": " + message),
        field_(std::move(field)),
        message_(std::move(message)),
        at_start_(at_start) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& message() const noexcept { return message_; }
  /// The table starts after the run does (else it, or an ISO 8608 road, ends before it).
  bool at_start() const noexcept { return at_start_; }

 private:
  std::string field_, message_;
  bool at_start_ = false;
};

/// Throws CoverageError when a profile that ends does not cover a run of `duration_s`
/// from t = 0: a CSV table whose first row comes after t = 0 (x = 0) or whose last row comes
/// before the end of the run (the message starts "road.file: "), or an ISO 8608 road whose length_m
/// is shorter than speed x duration (it would repeat; "road.length_m: "). The message says where
/// the profile ends, when the run ends and what to change. Other kinds are defined everywhere. A
/// duration that is not a finite number >= 0 is an error too.
void check_covers(const Profile& p, double duration_s);

/// Every kind's name, in Profile's order ("step", "ramp", ..., "csv" for a Table, "iso8608"):
/// the names a scenario's [road] kind takes.
const std::vector<std::string>& profile_kinds();
/// The kind's name of `p` (from profile_kinds()).
std::string kind_name(const Profile& p);

}  // namespace ridelab::road
