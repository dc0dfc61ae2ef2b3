#pragma once
// H2 (LQR) design and exact covariances on any linear plant driven by a white road velocity.
//
// ISO 8608 roads of waviness 2 have a white road velocity: at speed v its two-sided intensity is
// W = 2 pi^2 n0^2 Gd(n0) v [m^2/s^3] (E[w'(t) w'(s)] = W delta(t - s)). The design model is
//
//   s = [x; w; xf]:  x = [q; q'] the plant's state, w each contact's road height, xf the states
//                    of the ISO 2631-1 Wk filter on the comfort signal;
//   s' = A s + B u + G nu,  nu the road velocity of each contact (white, intensity W each);
//   z  = Cz s + Dz u        the performance outputs below (none has a direct road term).
//
// Two traps are avoided by construction:
// - The dynamic tyre load holds c_t w', white noise with infinite variance when the tyre has
//   damping. The tyre outputs are therefore the tyre *spring* force k_t (w - z_wheel), from the
//   plant's tyre force signal without its rate terms; the output says so.
// - The road height is the integral of white noise (unbounded, not stabilisable). By default
//   the model is in relative coordinates: each position is taken from its static position on
//   the road under it, r = q - S w (S: the static response of the dofs to the road heights), so
//   the road heights leave the state and every state is stationary: s = [r; q'; xf]. A
//   controller that measures absolute heights gets r from them (DesignModel::to_design), and no
//   design can use an absolute position, whose variance on a real road is unbounded. Every
//   output must then be relative (travel, tyre deflection, accelerations); an absolute one
//   (a body height) is refused. The older alternative, a leak on each road height
//   (w' = -2 pi f_leak w + nu, road_leak_hz > 0), is kept for comparison: it lets an LQR use
//   absolute position and makes the frontier 1-2% optimistic at 0.005 Hz (docs/frontier.md).
//   A plant with several contacts (the half car) keeps it: its contacts are independent
//   inputs here, so their height difference is a random walk as well, and a static difference
//   loads the tyres unequally (no relative coordinates remove it; the wheelbase delay would).
//
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ridelab/linalg/riccati.hpp"

#include "ridelab/model/mechanical_plant.hpp"

namespace ridelab::control::h2 {

/// x' = A x + B u, y = C x + D u.
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
};

/// ISO 2631-1 Wk as an analogue state space from acceleration to weighted acceleration: the
/// standard's four sections (band limit 0.4-100 Hz, transition, upward step), 8 states.
/// |C (j w - A)^-1 B + D| equals metrics::wk_gain(w / 2 pi).
StateSpace wk_filter();

/// The road leak of a plant with several contacts (see above) [Hz].
inline constexpr double kMultiContactLeakHz = 0.005;

struct DesignOptions {
  /// The signal whose acceleration is the comfort output (empty: the plant's floor
  /// acceleration, body_accel_m_s2 for the quarter cars, floor_accel_m_s2 for the half car).
  std::string comfort_signal;
  bool wk_states = true;  ///< append the Wk filter of the comfort signal (needed for a_w)
  /// 0: relative coordinates, no road state (the default, exact) for a plant with one contact;
  /// kMultiContactLeakHz for one with several. > 0: the road heights are states with this leak
  /// (absolute coordinates).
  double road_leak_hz = 0;
};

/// One output: z = c s + d u + e nu (e: a direct road-velocity term, zero for every
/// performance output; a wheel acceleration measured by an estimator has one).
struct Output {
  std::string
      name;  ///< "comfort", "comfort_wk", "front_travel", "front_tyre_spring", "front_force"
  Eigen::RowVectorXd c, d, e;
};

struct DesignModel {
  /// The plant's state names (its positions relative to the road in relative coordinates),
  /// then "road_m"/"front_road_m" with a leak, then "wk_1".."wk_8".
  std::vector<std::string> states;
  std::size_t plant_states = 0;  ///< the plant's (relative) state, s.head(plant_states)
  std::size_t contacts = 0;      ///< road inputs (the columns of G), one per contact
  std::size_t road_states = 0;   ///< then one road height per contact (leak only; else 0)
  std::size_t wk_states = 0;     ///< then the Wk states (0 or 8)
  bool relative = true;          ///< relative coordinates (road_leak_hz == 0)
  /// The first plant_states + road_states design states from the plant's state and road
  /// heights [x; w] (plant_states + contacts columns): r = q - S w in relative coordinates,
  /// the identity with a leak.
  Eigen::MatrixXd to_design;
  std::vector<double> tyre_stiffness_N_per_m;  ///< per contact (tyre deflection = spring / k_t)
  Eigen::MatrixXd A, B, G;
  Output comfort;                     ///< the comfort signal, unweighted [m/s^2]
  Output comfort_wk;                  ///< its Wk-weighted value (empty c when wk_states == 0)
  std::vector<Output> travel;         ///< per actuator: the corner's deflection (X1 - X2) [m]
  std::vector<Output> tyre_spring;    ///< per contact: the tyre spring force k_t (w - z_wheel) [N]
  std::vector<double> static_load_N;  ///< per contact, for the tyre load fraction
  std::vector<Output> force;          ///< per actuator: u [N]
  /// Which signal the comfort output is ("body_accel_m_s2").
  std::string comfort_signal;
  double road_leak_rad_s = 0;
};

/// Any linear signal of the plant (its index in plant.signals()) as an output of the design
/// model `d` was built from, with its direct road-velocity term in `e`. Throws
/// std::invalid_argument for a signal the plant computes itself, and in relative coordinates
/// for an absolute one (a height, whose variance on the road is unbounded).
Output signal_output(const model::MechanicalPlant& plant, const DesignModel& d, std::size_t signal);

/// Throws std::invalid_argument naming the reason: the plant is not linear (unrestrained
/// cargo), the comfort signal is unknown or has a direct road-velocity term.
DesignModel design_model(const model::MechanicalPlant& plant, const DesignOptions& options = {});

/// The cost: integral of q_accel a^2 + q_travel sum travel^2 + q_tyre sum tyre_deflection^2 +
/// r_force sum u^2, with a the comfort acceleration (Wk-weighted when `wk`). The tyre
/// deflection is the tyre spring force over k_t, in metres.
struct Weights {
  double q_accel = 1, q_travel = 0, q_tyre = 0, r_force = 1e-8;
  bool wk = false;
  /// Throws FieldError naming the key (q_accel, q_travel, q_tyre, r_force): negative or
  /// non-finite, r_force not positive, all of q zero.
  void validate() const;
};

/// The LQR's cost as the integral of s'Qs + 2 s'Nu + u'Ru over the design states (lqr_gain's).
struct LqrCost {
  Eigen::MatrixXd Q, N, R;
};
LqrCost lqr_cost(const DesignModel& d, const Weights& w);
/// The continuous LQR of lqr_cost: its gain K and its cost-to-go X (the cost from s is s'Xs).
linalg::CareSolution lqr_solution(const DesignModel& d, const Weights& w);

/// The LQR gain, u = -K s (K is actuators x states; zero columns on the Wk states unless
/// weights.wk). Throws FieldError (weights), std::invalid_argument (wk weighting on a model
/// without Wk states), linalg::SolveError (an unstabilisable configuration, a failed solve).
Eigen::MatrixXd lqr_gain(const DesignModel& d, const Weights& w);

/// Exact steady-state RMS values of the closed loop s' = (A - B K) s + G nu, from a Lyapunov
/// equation. K empty: the passive plant (u = 0).
struct Rms {
  double aw_m_s2 = 0;            ///< the Wk-weighted comfort acceleration (NaN without Wk states)
  double accel_m_s2 = 0;         ///< the same unweighted
  std::vector<double> travel_m;  ///< per actuator
  std::vector<double> tyre_load_fraction;  ///< per contact: RMS tyre spring force / static load
  std::vector<double> force_N;             ///< per actuator
  std::vector<double> state;               ///< per design state (DesignModel::states)
  double max_travel_m() const;
  double max_tyre_load_fraction() const;
  double max_force_N() const;
};
/// Throws linalg::SolveError when the closed loop is not stable.
Rms closed_loop_rms(const DesignModel& d, const Eigen::MatrixXd& K, double intensity_m2_s3);

/// The two-sided intensity of the road velocity of an ISO 8608 road of waviness 2:
/// 2 pi^2 n0^2 Gd(n0) v, with n0 = 0.1 cycles/m and Gd(n0) in m^3.
double iso8608_velocity_intensity(double gd_n0_m3, double speed_m_per_s);

}  // namespace ridelab::control::h2
