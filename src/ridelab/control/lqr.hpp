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

class Lqr final : public Controller {
 public:
  Lqr(std::shared_ptr<const LqrLaw> law, std::size_t actuator);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  const LqrLaw& law() const noexcept { return *law_; }
  /// The full-state law with its digital Wk filter, or the LQG's Kalman filter; nullopt when a
  /// measured signal holds the road velocity directly (a wheel acceleration with tyre damping:
  /// white noise, sampled), which no covariance of a sampled signal can hold.
  std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                      double dt_s) const override;

 private:
  std::shared_ptr<const LqrLaw> law_;
  std::size_t actuator_;
  Eigen::VectorXd xf_, s_hat_, y_, u_;
  double a_state_ = 0;  // the comfort acceleration seen at the last sample, less its force term
  bool first_ = true;
};

}  // namespace ridelab::control
