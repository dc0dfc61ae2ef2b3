#pragma once
// LQR and LQG on any linear plant, one instance per actuator (each applies its row of one MIMO
// gain): the gains come from the H2 design model (h2.hpp), solved by SLICOT.
//
//   measure = full_state: u = -K s with s = [x; w; xf]: the plant's state, each contact's road
//     height (so that the tyre deflection is known, as full-state quarter-car LQR assumes) and,
//     with weighting = "wk", the Wk filter of the comfort acceleration, run in the controller.
//   measure = estimated (LQG): u = -K s^, s^ from a steady-state Kalman filter on what a car
//     measures: each corner's suspension deflection and the comfort (floor or body)
//     acceleration, optionally each wheel's acceleration. The process noise is the road's
//     white velocity (its intensity from the scenario's road); the measurement noises are the
//     sensors' RMS at the controller rate.
//
// The controller is sampled: the continuous design is applied with the forces held over each
// period, and the filters are the exact discretisations of their continuous forms over that
// period. A design whose sampled closed loop is unstable at the controller rate is refused
// (FieldError "r_force": raise the force penalty or the controller rate).
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "ridelab/control/controller.hpp"
#include "ridelab/control/h2.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::control {

struct LqrSpec {
  h2::Weights weights;
  bool estimated = false;  ///< measure = "estimated"
  bool measure_wheel_acceleration = false;
  double deflection_noise_m = 1e-4;       ///< RMS at the controller rate
  double acceleration_noise_m_s2 = 0.05;  ///< RMS at the controller rate (body and wheel)
  /// Throws FieldError naming the key.
  void validate() const;
};

/// What every actuator's instance shares: the gain, the estimator, the indices of the signals
/// it reads, discretised for one controller period.
struct LqrLaw {
  h2::DesignModel design;
  Eigen::MatrixXd K;  ///< actuators x design states
  double period_s = 0;
  bool estimated = false;
  // full state: s = [x; w (road signals); xf]; xf' = Af xf + Bf a is stepped as
  // xf+ = Phi_f xf + Gamma_f a with a the comfort acceleration seen at the sample
  std::vector<std::size_t> road_signals;  ///< per contact, into the plant's signals
  std::size_t comfort_signal = 0;
  Eigen::MatrixXd phi_f, gamma_f;
  // estimated: s^+ = Phi_e s^ + Gamma_u u + Gamma_y y (the Kalman filter, exact over a period)
  std::vector<std::size_t> measured_signals, force_signals;
  Eigen::MatrixXd phi_e, gamma_u, gamma_y;
  Eigen::MatrixXd measurement_D;  ///< the measured signals' force terms
  Eigen::MatrixXd L;              ///< the continuous Kalman gain (for reports and tests)
  /// The largest |eigenvalue| of the sampled closed loop (< 1: stable).
  double sampled_spectral_radius = 0;
};

/// Designs the law for a plant. `road_intensity_m2_s3` is the road velocity's two-sided
/// intensity (h2::iso8608_velocity_intensity), used by the Kalman filter. Throws FieldError
/// (a key), std::invalid_argument (a nonlinear plant), linalg::SolveError (an unsolvable
/// Riccati equation: an unstabilisable configuration).
std::shared_ptr<const LqrLaw> design_lqr(const model::MechanicalPlant& plant, const LqrSpec& spec,
                                         double controller_rate_hz, double road_intensity_m2_s3);

/// The design states a law reads at each sample: with full state s = [to_design [x; w]; xf],
/// the plant's state and road heights in design coordinates and the digital Wk filter's states;
/// estimated (LQG), the Kalman filter's s^. The one reader of them: Lqr's and a fuzzy
/// controller's on the same states (FuzzyMapping::design).
class DesignStates {
 public:
  explicit DesignStates(std::shared_ptr<const LqrLaw> law);
  void reset();
  /// The states at this sample (size law().design.A.rows()), once per sample: the filters step
  /// over the period that just ended with the forces held over it (m.signals).
  const Eigen::VectorXd& read(const Measurement& m, double dt_s);
  const LqrLaw& law() const noexcept { return *law_; }
  std::size_t size() const noexcept { return static_cast<std::size_t>(s_.size()); }

 private:
  std::shared_ptr<const LqrLaw> law_;
  Eigen::VectorXd s_, xf_, y_, xw_;
  double a_state_ = 0;  // the comfort acceleration seen at the last sample, less its force term
  bool first_ = true;
};

/// u = sum over the design states of (-K_ij) s_j for actuator i, summed from +0 in the states'
/// order: the order a first-order Sugeno consequent sums in (fuzzy/term.cpp sugeno_value), so
/// that a FIS holding -K's row (ridelab fis from-lqr) gives the same bits.
class Lqr final : public Controller {
 public:
  Lqr(std::shared_ptr<const LqrLaw> law, std::size_t actuator);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  const LqrLaw& law() const noexcept { return states_.law(); }
  /// The full-state law with its digital Wk filter, or the LQG's Kalman filter; nullopt when a
  /// measured signal holds the road velocity directly (a wheel acceleration with tyre damping:
  /// white noise, sampled), which no covariance of a sampled signal can hold.
  std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                      double dt_s) const override;

 private:
  DesignStates states_;
  std::size_t actuator_;
  std::vector<double> gain_;  // -K's row of this actuator
};

/// Actuator `actuator`'s law as a first-order Sugeno FIS of one rule over the design states
/// (`states`'s names, ranges +-range_sigmas times each state's RMS `state_rms`): every input's
/// one set is 1 far beyond its range, and the consequent is -K's row with a zero constant, so
/// that evaluated on the same states with out_of_range = "as-is" it gives Lqr's force bit for
/// bit. The output's range is +-range_sigmas times `force_rms`.
fuzzy::FisSpec lqr_fis(const LqrLaw& law, std::size_t actuator, const std::string& name,
                       const std::vector<double>& state_rms, double force_rms, double range_sigmas);

}  // namespace ridelab::control
