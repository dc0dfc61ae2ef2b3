#pragma once
// Internal to the scenario reader: the readers of the four families of kinds, each backed by
// one table of kinds (vehicle_kinds.cpp, road_kinds.cpp, controller_kinds.cpp,
// actuator_kinds.cpp). Each reads only
// its kind's keys from a TableReader and leaves the table's finish() to the caller.
#include <filesystem>
#include <string>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/controller_spec.hpp"
#include "ridelab/scenario/table_reader.hpp"

namespace ridelab::scenario::detail {

/// [vehicle]: `model` (default "quarter_car", one of model::vehicle_kinds()) and that model's
/// keys and sub-tables ([vehicle.cargo], [vehicle.front], [vehicle.rear]), validated.
model::VehicleSpec read_vehicle(TableReader& r);

/// The names of the vehicle models that can carry [vehicle.cargo].
std::vector<std::string> models_with_cargo();
/// The distance between a vehicle's first and last road contact (0 with one contact): > 0 needs
/// the travel speed, for the delay between the axles.
double wheelbase_m(const model::VehicleSpec& v);

struct RoadContext {
  std::filesystem::path base;  // the scenario's folder: a csv road's file is relative to it
  double duration_s = 0;       // the run's duration (an ISO 8608 road's default length)
};
struct RoadRead {
  road::Profile profile;
  std::string file;  // a csv road's profile file, else ""
  /// The travel speed: a spatial road's own, a road in time's optional speed_m_per_s, else 0.
  double speed_m_per_s = 0;
};
/// [road]: `kind` (default "step", one of road::profile_kinds()) and its keys, validated.
RoadRead read_road(TableReader& r, const RoadContext& c);

/// A [[controllers]] table's kind-specific keys for `kind` (one of controller_kinds()),
/// validated; a fuzzy kind's .fis is resolved against `base`. Does not build the controller.
ControllerParams read_controller(TableReader& r, const std::string& kind,
                                 const std::filesystem::path& base);

/// [actuator]: `kind` (default "ideal", one of control::actuator_kinds()) and that kind's own
/// keys into its spec (actuator_kinds.cpp: one reader per alternative of
/// control::ActuatorKind); validated.
control::ActuatorSpec read_actuator(TableReader& r);

// The tables scenario.cpp reads itself, one function each so that scenario_keys() can run them.
/// The file's top: `name` (default the file's stem: s.path must be set) and `description`.
void read_header(TableReader& top, Scenario& s);
/// [simulation] into `sim`, validated (and at least 8 controller samples).
void read_simulation(TableReader& r, sim::SimConfig& sim);
/// [metrics] into s.metrics, s.protection and s.profiles, against s.sim's record; `profiles`'
/// files are relative to `base`.
void read_metrics(TableReader& r, Scenario& s, const std::filesystem::path& base);
/// [output]: dir, traces.
void read_output(TableReader& r, Scenario& s);
/// A [[controllers]] table's `name` (a plain name) and `kind` (not yet checked to be a kind).
std::string read_controller_name(TableReader& r);
std::string read_controller_kind(TableReader& r);

}  // namespace ridelab::scenario::detail
