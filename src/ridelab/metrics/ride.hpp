#pragma once
// What the cargo feels: comfort, suspension travel, road holding, settling, goods safety and
// actuator effort of one run, from its recorded signals.
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ridelab/metrics/chatter.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/model/plant.hpp"
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/sim/trace.hpp"

namespace ridelab::metrics {

inline constexpr double kStandardGravity = model::kGravity_m_s2;  // m/s^2

/// The limits the metrics are measured against ([metrics] in a scenario).
struct RideConfig {
  double bump_stop_m = 0.08;  ///< suspension travel to the bump stop, either way
  double fragility_g = 1.0;   ///< the goods' limit on the floor acceleration
  double grms_low_hz = 1.0;   ///< the band of Grms (clipped to the Nyquist frequency)
  double grms_high_hz = 200.0;
  /// Throws FieldError naming the scenario key: bump_stop_m, fragility_g, grms_band_hz (for
  /// grms_low_hz and grms_high_hz).
  void validate() const;
};

/// One corner (axle) of a plant with several: its travel, road holding and actuator.
struct CornerMetrics {
  std::string prefix;  ///< "front_", "rear_"
  double travel_peak_m = 0, travel_rms_m = 0, travel_margin_m = 0, time_beyond_bump_stop_s = 0;
  double static_load_N = 0, tyre_load_peak_fraction = 0, tyre_load_rms_fraction = 0;
  double time_tyre_unloaded_s = 0;
  double force_peak_N = 0, force_rms_N = 0, power_peak_W = 0, energy_J = 0;
  ChatterMetrics chatter;  ///< of this corner's force (metrics/chatter.hpp)
};

/// The goods themselves, when the plant carries cargo on packaging.
struct CargoMetrics {
  AccelerationMetrics accel;  ///< the cargo's own acceleration
  double peak_g = 0, grms_g = 0, fragility_margin_g = 0;
  bool fragility_exceeded = false;
  double contact_force_peak_N = 0;
  /// Unrestrained cargo: the time it spends off its packaging, how often it leaves, how high
  /// it rises and the fastest impact (closing speed on landing) [m/s]. 0 for restrained cargo.
  double time_lifted_s = 0, lift_offs = 0, gap_peak_m = 0, impact_velocity_m_s = 0;
};

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct RideMetrics {
  AccelerationMetrics body;  ///< the load floor's acceleration (the body x1'' on a quarter car)''
  // suspension travel x1 - x2 (with several corners: the worst corner, each in `corners`)
  double travel_peak_m = 0, travel_rms_m = 0, bump_stop_m = 0, travel_margin_m = 0;
  double time_beyond_bump_stop_s = 0;
  // road holding: the dynamic tyre load against the static load (m1 + m2) g
  double static_load_N = 0, tyre_load_peak_fraction = 0, tyre_load_rms_fraction = 0;
  double time_tyre_unloaded_s = 0;  ///< dynamic load <= -static: the tyre leaves the road
  // settling times (NaN: not settled)
  double settle_deflection_2pct_s = 0, settle_deflection_5pct_s = 0;
  double settle_body_2pct_s = 0, settle_body_5pct_s = 0;
  // goods
  double floor_peak_g = 0, fragility_g = 0, fragility_margin_g = 0;
  bool fragility_exceeded = false;
  double grms_g = 0, grms_low_hz = 0, grms_high_hz = 0;
  double time_liftoff_s = 0;  ///< floor acceleration below -1 g: loose cargo lifts off
  // actuator
  double force_peak_N = 0, force_rms_N = 0, power_peak_W = 0, energy_J = 0;
  /// The force's chatter (metrics/chatter.hpp). With several corners: the largest flip count,
  /// flip share and zig-zag share of any corner, the earliest first and latest last flip, the
  /// content above 50 Hz summed in squares as force_rms_N is (and its share of force_rms_N),
  /// flagged when any corner is; each corner's own in `corners`.
  ChatterMetrics chatter;
  /// The actuator against its demand (every kind but an exact "ideal" one records the demand,
  /// control/actuator.hpp): the demand's RMS; the error demand - delivered, RMS and peak [N]; the
  /// share of the demand delivered, sum(u d) / sum(d^2) (1 = all of it, 0 = none: the delivered
  /// force's projection on the demand; NaN when nothing was demanded); the share of samples at a
  /// limit. Without the columns (an exact force source) 0, 0, 1, 0. With several corners: the worst
  /// corner's.
  double demand_rms_N = 0;  ///< the demand's RMS (0 without the columns: then force_rms_N)
  double tracking_rms_N = 0, tracking_peak_N = 0, delivered_share = 1, at_limit_share = 0;
  bool has_demand = false;  ///< the trace had the demand (not in named_values)
  /// A piezo stack's electrical side (NaN for the other kinds): the peak |voltage| and |current|,
  /// the peak and mean power into the stacks and the energy the amplifiers supplied (summed
  /// over the corners).
  double voltage_peak_V = kNoValue, current_peak_A = kNoValue, electrical_power_peak_W = kNoValue,
         electrical_power_mean_W = kNoValue, electrical_energy_J = kNoValue;
  /// A piezo stack's mechanical limits (NaN for the other kinds; control/piezo.hpp): the share of
  /// samples its own stroke is beyond its free stroke and its load outside [-tensile limit,
  /// blocked force]; its peak |stroke| from rest [m] and its load's extremes [N], compression
  /// positive. With several corners: the largest share and peak, the extremes over all.
  double overstroke_share = kNoValue, overload_share = kNoValue;
  double stack_stroke_peak_m = kNoValue, stack_load_min_N = kNoValue, stack_load_max_N = kNoValue;
  /// The stack broke a limit on some sample (the terminal's and report's warning).
  bool stack_limits_broken() const { return overstroke_share > 0 || overload_share > 0; }
  /// Per corner, for plants with more than one (the half car); empty for the quarter cars.
  std::vector<CornerMetrics> corners;
  /// Pitch (the half car): peak and RMS angle [rad] and acceleration [rad/s^2]; 0 without.
  bool has_pitch = false;
  double pitch_peak_rad = 0, pitch_rms_rad = 0, pitch_accel_rms_rad_s2 = 0;
  std::optional<CargoMetrics> cargo;
};

/// The comfort figures of one acceleration signal of a trace recorded from `plant`, from row
/// `first` on: acceleration_metrics() of its samples and of its period means, from its velocity
/// signal (Plant::velocity_signal) when the plant records one, else of its samples alone. The
/// one place ride_metrics, the cargo's metrics and the frontier's simulated placement read
/// comfort from.
AccelerationMetrics signal_acceleration_metrics(const sim::Trace& trace, const model::Plant& plant,
                                                std::size_t signal, std::size_t first = 0);

/// The fewest samples a trace needs for ride_metrics. A scenario asks for more: at least this
/// many controller samples after t = 0 (duration_s * controller_rate_hz >= 8), checked when it
/// is read.
inline constexpr std::size_t kMinTraceSamples = 8;

/// The metrics of a trace recorded from `plant` (its columns are read by the plant's signal
/// names). Throws std::invalid_argument for a trace of fewer than kMinTraceSamples samples,
/// std::out_of_range for a trace without the plant's columns.
RideMetrics ride_metrics(const sim::Trace& trace, const model::Plant& plant,
                         const RideConfig& config);
/// The same for the paper's quarter car.
RideMetrics ride_metrics(const sim::Trace& trace, const model::QuarterCarParams& vehicle,
                         const RideConfig& config);

/// Every number of RideMetrics with its name and unit, in a fixed order (for CSV and JSON):
/// the quarter car's 43, then per corner (front_travel_peak_m, ...) and the cargo's
/// (cargo_peak_g, ...) when the plant has them. Booleans are 0/1; NaN stands for "not settled"
/// (and, for chatter_first_s / chatter_last_s, "no flip").
std::vector<std::pair<std::string, double>> named_values(const RideMetrics& m);

/// The names named_values() gives for a run of `plant` (its corners, pitch and cargo), in the
/// same order, without running it.
std::vector<std::string> metric_names(const model::Plant& plant);

/// The time after which x stays within `fraction` of its largest excursion from its final
/// value (the last sample); NaN when that happens only in the last 10% of the record (a signal
/// that is still moving has not settled).
double settling_time(std::span<const double> t, std::span<const double> x, double fraction);

}  // namespace ridelab::metrics
