#pragma once
// The H2-optimal comfort-travel trade-off of a scenario's vehicle on its ISO 8608 road, the
// passive car and its best damping on the same axes, and every controller of the scenario placed
// on them by simulation.
//
// The road: ridelab's ISO 8608 roads have waviness 2 (Gd(n) = Gd(n0) (n / n0)^-2; there is no
// road.waviness key), so the road velocity is white at speed v, of two-sided intensity
// W = 2 pi^2 n0^2 Gd(n0) v (control/h2.hpp). Other roads are refused (road.kind).
//
// The frontier: full-state LQR on the design model of control/h2.hpp (the plant in coordinates
// relative to the road, no road state, and the ISO 2631-1 Wk filter of the comfort signal),
// minimising
//   a_w^2 + q_travel sum travel^2 + q_tyre sum tyre_deflection^2 + r_force sum u^2
// (control::h2::Weights with q_accel = 1, wk = true). q_travel runs over a log grid; for each,
// q_tyre is raised from 0 (bisection on log q_tyre) until the largest RMS tyre spring load is at
// most the passive car's. The points that are Pareto-optimal in (travel, a_w) are kept, sorted by
// travel: a_w falls as travel grows. Every RMS is exact (a Lyapunov equation).
//
// Two traps, avoided on purpose and said so in the output:
// - With tyre damping, the dynamic tyre load c_t w' + k_t (w - z_w) holds white noise: infinite
//   variance under a white road velocity. The constraint is on the tyre *spring* force
//   k_t (w - z_w), the tyre deflection, for the frontier and for the simulated controllers alike.
// - A Wk-weighted LQR with a vanishing force penalty is degenerate: it moves the acceleration to
//   frequencies Wk ignores, with ever larger forces (one such design: a_w 0.16 m/s^2 with a 32 kN
//   RMS force and a 65 m/s^2 unweighted RMS acceleration). r_force stays positive (the default
//   rule below), and every point reports its RMS force and unweighted RMS acceleration.
//
// Several corners (the half car): the travel and the tyre load of a point are the larger axle's.
// The design model takes the contacts as independent white inputs (control/h2.hpp); the
// simulated controllers meet the same road at the rear a wheelbase later.
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/trace.hpp"

namespace ridelab::analysis {

/// The road velocity's two-sided intensity [m^2/s^3] of a scenario's ISO 8608 road
/// (control::h2::iso8608_velocity_intensity of its class and speed). Throws
/// scenario::ScenarioError at road.kind for any other road.
double road_velocity_intensity(const scenario::Scenario& s);

/// Checks that the frontier applies to the scenario: an ISO 8608 road (road.kind) and a linear
/// mechanical plant (vehicle.cargo.restrained for unrestrained cargo, vehicle.model for a plant
/// that is not a MechanicalPlant). Throws scenario::ScenarioError naming the key.
void check_frontier_scenario(const scenario::Scenario& s);

struct FrontierOptions {
  /// The comfort signal whose a_w is minimised: a plant signal name ("cargo_accel_m_s2"), or ""
  /// for the plant's floor acceleration (body_accel_m_s2, the half car's floor_accel_m_s2).
  std::string signal;
  /// The force penalty [(m/s^2)^2 / N^2]. 0: the default rule, r_force = (0.1 / m)^2 with m the
  /// vehicle's total mass on its tyres [kg]: 1 N of force costs as much as 0.1 / m [m/s^2] of
  /// a_w. On the paper car a tenth of it lowers the frontier's a_w at the passive travel by 0.9%
  /// but nearly doubles the unweighted acceleration (the degenerate direction): see
  /// docs/frontier.md.
  double r_force = 0;
  /// The q_travel grid: points per decade, and decades either side of the scale
  /// (a_w / travel)^2 of the passive car; widened by whole decades (up to `max_extra_decades`
  /// each way) until the frontier's travel spans [0.5, 2] x the passive car's, or a decade
  /// more moves its end by less than 0.1% (the force penalty or the tyre limit binds).
  std::size_t points_per_decade = 4;
  double decades_below = 3, decades_above = 5;
  std::size_t max_extra_decades = 6;
  /// The damping scales of the optimal-passive curve (log grid), then refined at the minimum.
  double damping_scale_min = 0.05, damping_scale_max = 20;
  std::size_t damping_points = 61;
  /// control::h2::DesignOptions::road_leak_hz: 0, relative coordinates (exact); > 0 the older
  /// leaky road heights, 1-2% optimistic at 0.005 Hz (for comparison)
  double road_leak_hz = 0;
  /// Throws FieldError naming the option (signal is checked by frontier()).
  void validate() const;
};

/// One design on the frontier (every RMS exact).
struct FrontierPoint {
  double travel_rms_m = 0;            ///< the larger axle's
  double aw_m_s2 = 0;                 ///< the comfort signal, Wk-weighted
  double tyre_load_rms_fraction = 0;  ///< the larger axle's tyre spring load / static load
  double force_rms_N = 0;             ///< the larger actuator's
  double accel_rms_m_s2 = 0;          ///< the comfort signal, unweighted
  double q_travel = 0, q_tyre = 0;
};

/// A passive car (u = 0) with its damping scaled (exact RMS).
struct PassivePoint {
  double damping_scale = 1;
  std::vector<double> damping_N_s_per_m;  ///< per corner, scaled (front, rear for the half car)
  double travel_rms_m = 0, aw_m_s2 = 0, tyre_load_rms_fraction = 0, accel_rms_m_s2 = 0;
};

struct Frontier {
  std::string signal;  ///< the comfort signal's name
  double intensity_m2_s3 = 0;
  double r_force = 0;                       ///< as used
  PassivePoint passive;                     ///< the vehicle as given
  std::vector<FrontierPoint> points;        ///< Pareto-optimal, by travel
  std::vector<PassivePoint> passive_curve;  ///< by damping scale
  PassivePoint optimal_passive;             ///< the damping of least a_w
  /// What the force penalty costs: the design at the passive car's travel (within its tyre
  /// load) with r_force / kSmallPenaltyFactor, its a_w and RMS force (as r_force -> 0 the
  /// Wk-weighted optimum degenerates: ever larger forces for ever less a_w). NaN when none
  /// reaches that travel.
  FrontierPoint small_penalty_at_passive_travel;
  std::size_t designs = 0;  ///< LQR designs solved (all bisection steps)
  double road_leak_hz = 0;  ///< the design model's (FrontierOptions)
  std::vector<std::string> notes;
};

/// The factor the force penalty is divided by for Frontier::small_penalty_at_passive_travel.
/// 100: beyond it SLICOT's Riccati solve fails on the paper car (the Hamiltonian's eigenvalues
/// come within rounding of the imaginary axis); an independent solve at r_force / 10^4 gives
/// 0.1757 m/s^2 with a 5.3 kN RMS force at the passive travel (docs/frontier.md).
inline constexpr double kSmallPenaltyFactor = 100;

/// The sweep on `vehicle` (a linear mechanical plant) under a white road velocity of `intensity`.
/// Throws std::invalid_argument for a plant without a linear form or an unknown or unfit signal
/// (from control::h2::design_model), FieldError for bad options.
Frontier frontier(const model::VehicleSpec& vehicle, double intensity_m2_s3,
                  const FrontierOptions& options = {});

/// The frontier's a_w at `travel_m`: log a_w linear in log travel between the points around it;
/// NaN outside the points' travel range (or with fewer than one point).
double aw_at_travel(const std::vector<FrontierPoint>& points, double travel_m);
/// The same for the force and the unweighted acceleration of the designs around it.
FrontierPoint point_at_travel(const std::vector<FrontierPoint>& points, double travel_m);

/// `vehicle` with every suspension damper scaled by `scale` (both axles of a half car).
model::VehicleSpec with_damping_scaled(const model::VehicleSpec& vehicle, double scale);
/// Its suspension dampers, per corner.
std::vector<double> suspension_damping(const model::VehicleSpec& vehicle);

/// What a simulated run measures, on the frontier's axes.
struct SimulatedRms {
  double travel_rms_m = 0;                    ///< the larger corner's
  double aw_m_s2 = 0;                         ///< the signal's, digital Wk at the trace's rate
  double accel_rms_m_s2 = 0;                  ///< unweighted
  double tyre_load_rms_fraction = 0;          ///< the larger corner's tyre spring load (see below)
  double tyre_load_dynamic_rms_fraction = 0;  ///< the recorded tyre force, damping included
  double force_rms_N = 0;                     ///< the larger actuator's
  bool tyre_spring = true;  ///< false: the spring force could not be formed (dynamic load used)
};

/// The RMS values of `trace` (recorded from `plant`) from `from_s` on. The tyre spring load is
/// formed from the trace's displacement columns (the tyre force's height and road terms without
/// its rate terms, as a least-squares combination of the columns that are pure displacements;
/// exact for every ridelab vehicle); when that is impossible the dynamic load is used and
/// `tyre_spring` is false. Throws std::invalid_argument for an unknown signal or fewer than 8
/// samples after from_s.
SimulatedRms simulated_rms(const sim::Trace& trace, const model::MechanicalPlant& plant,
                           const std::string& signal, double from_s);

/// A mean and its 95% confidence half-width (0 for an exact value).
struct Estimate {
  double mean = 0, ci95 = 0;
};

/// One controller of the scenario on the frontier's axes.
struct ControllerPoint {
  std::string name;
  /// "exact": a linear law on an ideal actuator, the sampled loop's covariances
  /// (sampled_covariance.hpp), the same whatever the road's seed or length. "simulated": the
  /// mean over `seeds` road samples of the frontier's own model (below), with 95% intervals.
  std::string method;
  SimulatedRms rms;              ///< exact values, or the means (the plain means of the samples)
  std::size_t seeds = 0;         ///< simulated: road samples
  double sample_duration_s = 0;  ///< simulated: each sample's run, settle included
  Estimate aw, travel;           ///< [m/s^2], [m]: with the control variate (below)
  /// The excess of the mean a_w over the frontier at the mean travel, its interval by the delta
  /// method (the frontier's slope there); NaN off the frontier's travel range
  Estimate excess_percent;
  double excess_ci95_plain = 0;           ///< the excess's half-width without the control variate
  double aw_frontier_at_travel_m_s2 = 0;  ///< NaN outside the frontier's travel range
  double aw_excess_percent = 0;           ///< = excess_percent.mean
  double force_frontier_at_travel_N = 0;  ///< the frontier design's RMS force there, or NaN
  std::string note;
};

/// How the simulated controllers are placed.
struct PlacementOptions {
  /// The 95% half-width asked of each simulated excess [percentage points]. Two stages: a
  /// pilot of `min_seeds` road samples, then as many as its interval says the precision needs
  /// (at most `max_seeds`), the interval of all of them reported (it may end a little wider
  /// than asked, and says so).
  double precision_pp = 3;
  std::size_t min_seeds = 16, max_seeds = 128;
  /// Throws FieldError naming precision or seeds.
  void validate() const;
};

/// Called with (controller index, its name) before each is placed.
using ControllerProgress = std::function<void(std::size_t, const std::string&)>;

/// Places the controllers of a scenario against its frontier `f`.
/// - Exact when it can be: every controller with a linear law (control/linear_law.hpp: passive,
///   PID without a limit, skyhook, LQR/LQG without a wheel accelerometer) on an exact ideal
///   actuator.
/// - Otherwise simulated on road samples of the frontier's own model: the scenario's ISO road
///   with its band widened to (0.02 Hz ... 100 Hz) / speed (within what its step resolves) and
///   its seed varied, each run settle_s() longer than its measured part (at least 20 s),
///   started from rest. Each sample is paired with the passive car on the same road and an
///   ideal actuator, whose exact values are known: a regression control variate, which cancels
///   most of the sample's own intensity and band. Mean and 95% interval (Student t) with and
///   without it.
/// The passive samples are kept between calls (a tune places many candidates on the same roads);
/// place() may be called from several threads at once.
class Placement {
 public:
  /// Throws FieldError (options), what frontier checks throw.
  Placement(const scenario::Scenario& s, const Frontier& f, PlacementOptions o = {});
  /// Throws what evaluation::evaluate throws (a simulation error names the controller).
  ControllerPoint place(const scenario::ControllerSpec& spec) const;
  /// The exact point, or nullopt with `why` (used by place).
  std::optional<ControllerPoint> place_exactly(const scenario::ControllerSpec& spec,
                                               std::string& why) const;
  const Frontier& frontier() const noexcept { return f_; }
  const std::vector<std::string>& notes() const noexcept { return notes_; }
  /// The part of each simulated run its RMS values skip, the start from rest on a road that is
  /// not at rest: seven e-folds of the passive vehicle's slowest mode (modes(): the paper car's
  /// body mode, 1.57 Hz at damping ratio 0.111 with its tyre damping, decays by e in 0.91 s:
  /// 6.4 s).
  double settle_s() const noexcept { return settle_s_; }

 private:
  SimulatedRms passive_sample(std::size_t k) const;
  scenario::Scenario sample_scenario(std::size_t k) const;
  scenario::Scenario s_;
  Frontier f_;
  PlacementOptions o_;
  double settle_s_ = 0, duration_s_ = 0;
  mutable std::mutex mutex_;
  mutable std::map<std::size_t, SimulatedRms> passive_;  ///< by road sample
  std::vector<std::string> notes_;
};

}  // namespace ridelab::analysis
