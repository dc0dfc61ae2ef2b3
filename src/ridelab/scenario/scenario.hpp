#pragma once
// Scenario files (TOML): the vehicle, the road, the controllers to compare, the actuator, the
// solver, step, duration and controller rate. Read into plain structs; every unknown key or
// bad value is a ScenarioError naming the file, the line and the key.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/control/controller.hpp"
#include "ridelab/metrics/cargo_protection.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/metrics/table2_reading.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/controller_spec.hpp"
#include "ridelab/sim/simulate.hpp"

namespace ridelab::scenario {

/// A scenario that cannot be read. what() is "file:line: field: message": `field` is the
/// dotted key the error is about ("actuator.time_constant_s", "controllers[1].kp"); an error
/// about a value set by an override (no line) reads "file: field (as overridden): message".
/// file(), line() and field() give the parts to callers and tests without parsing.
class ScenarioError : public std::runtime_error {
 public:
  /// An error known only by its text (file, line and field empty).
  explicit ScenarioError(const std::string& what) : std::runtime_error(what) {}
  /// `line` 0: unknown (a whole-file error, a value or table an override created); `field`
  /// empty: not about one key (a TOML syntax error).
  ScenarioError(std::string file, std::size_t line, std::string field, std::string message,
                bool overridden = false)
      : std::runtime_error(format(file, line, field, message, overridden)),
        file_(std::move(file)),
        field_(std::move(field)),
        message_(std::move(message)),
        line_(line),
        overridden_(overridden) {}

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }
  /// The message without file, line and field.
  const std::string& message() const noexcept { return message_; }
  /// The value at fault was set by an override (--vary, --var), not written in the file.
  bool overridden() const noexcept { return overridden_; }

 private:
  static std::string format(const std::string& file, std::size_t line, const std::string& field,
                            const std::string& message, bool overridden) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!field.empty()) s += field + (overridden ? " (as overridden): " : ": ");
    return s + message;
  }
  std::string file_, field_, message_;
  std::size_t line_ = 0;
  bool overridden_ = false;
};

struct Scenario {
  std::string path;
  std::string name = "scenario";
  std::string description;
  /// [vehicle]: `model`, one of model::vehicle_kinds() (vehicle_kinds.cpp reads each):
  /// - "quarter_car" (the default): body_mass_kg, wheel_mass_kg, spring_rate_N_per_m,
  ///   tyre_rate_N_per_m, damping_N_s_per_m, tyre_damping_N_s_per_m, the paper's by default;
  /// - "quarter_car_cargo": the same keys and a required [vehicle.cargo]: mass_kg,
  ///   stiffness_N_per_m, damping_N_s_per_m (required), restrained (default true);
  /// - "half_car": body_mass_kg, pitch_inertia_kg_m2, [vehicle.front] and [vehicle.rear] with
  ///   axle_to_cg_m, wheel_mass_kg, spring_rate_N_per_m, damping_N_s_per_m, tyre_rate_N_per_m,
  ///   tyre_damping_N_s_per_m (all required), an optional [vehicle.cargo] as above plus
  ///   position_m (required; from the centre of gravity, positive forward, between the axles).
  model::VehicleSpec vehicle;
  /// [road]: `kind`, one of road::profile_kinds() (road_kinds.cpp reads each; default "step").
  road::Profile road = road::Step{};
  /// [actuator]: `kind`, one of control::actuator_kinds() (actuator_kinds.cpp reads each kind's
  /// own keys into its spec, control/actuator_spec.hpp; default "ideal"). One actuator for
  /// every controller of the scenario, one per corner.
  control::ActuatorSpec actuator;
  sim::SimConfig sim;
  std::vector<ControllerSpec> controllers;
  /// [metrics]: the limits comfort, travel and goods metrics are measured against.
  metrics::RideConfig metrics;
  /// How Table 2 is read off the runs ([metrics] table2_record_step_s, table2_acceleration).
  metrics::Table2Reading table2;
  /// [metrics]: the packaging analyses' parameters (psd_segment, srs_q, srs_band_hz, fatigue_b,
  /// fds_q, fds_band_hz, rms_window_s, critical_delta_v_m_s, critical_acceleration_g; the Grms
  /// band is grms_band_hz) and the truck test profiles to compare with (`profiles`: names of
  /// data/profiles, or .toml files relative to the scenario; default every shipped profile).
  metrics::CargoProtectionConfig protection;
  std::vector<metrics::PsdProfile> profiles;
  /// The profile files `profiles` named (resolved), for input_files().
  std::vector<std::string> profile_files;
  /// [output]: where `ridelab simulate` writes when --out is not given (relative to the
  /// working directory), and whether to write the per-sample traces.
  std::string output_dir;
  bool write_traces = true;
  /// The road profile file of a `csv` road (resolved against the scenario's folder), else "".
  std::string road_file;
  /// The travel speed [m/s]: a spatial road's own speed (bump, pothole, speed_bump, iso8608,
  /// csv in x), or the optional [road] speed_m_per_s of a road in time (step, ramp, sine, csv
  /// in t), used only for the delay between axles; 0 when neither (allowed only for vehicles
  /// with one contact: a half car without it is an error at road.speed_m_per_s). A half car's rear
  /// tyre meets the road wheelbase / speed after the front one.
  double road_speed_m_per_s = 0;
  /// What the scenario's runs do not quite resolve (sim/resolution.hpp: the road's content near
  /// the step's or the controller rate's limit), one sentence each; a road the run cannot
  /// resolve at all is refused instead. `ridelab simulate` prints them and writes them into
  /// metrics.json ("warnings") and report.html.
  std::vector<std::string> warnings;
};

/// Every file a scenario reads: the scenario itself, its .fis files and road profile. Output
/// folders must not hold any of them (report/output_folder.hpp).
std::vector<std::string> input_files(const Scenario& s);

/// One edit of a scenario before it is read: a dotted key (`vehicle.body_mass_kg`,
/// `vehicle.front.damping_N_s_per_m`, `vehicle.cargo.mass_kg`, `road.height_m`,
/// `controllers.pid.kp` by controller name or `controllers.2.kp` by 0-based position) and a value
/// in TOML syntax (`1500`, `0.2`, `true`, `"bump"`; a bare word is a string).
struct Override {
  std::string key;
  std::string value;
};

/// Reads and validates a scenario file; .fis files are checked to exist and parse.
Scenario read_scenario(const std::string& path);
/// The same with edits applied first. A key that does not name a place in the scenario
/// (unknown table, no such controller) is a ScenarioError naming the key.
Scenario read_scenario(const std::string& path, const std::vector<Override>& overrides);

/// The scenario file as TOML text with `overrides` applied and its relative file paths (.fis,
/// road CSV) made absolute, so that the text runs from any folder; or, with `relative_to` (a
/// folder), every such path relative to it, for a text that will be saved there and kept with
/// its files (a fit in data/paper-fitted/). Comments are not kept.
std::string scenario_text(const std::string& path, const std::vector<Override>& overrides,
                          const std::string& relative_to = "");

}  // namespace ridelab::scenario
