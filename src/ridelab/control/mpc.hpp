#pragma once
// Model-predictive control (kind = "mpc"), the constrained reference of the fuzzy-control
// issue: at each controller sample, the forces of the next `horizon` periods that minimise the
// LQR's cost (lqr.hpp's weights) over the horizon, plus the continuous LQR's cost-to-go at its
// end, subject to what the actuator can give:
//   |f| <= max_force_N, |f_k - f_k-1| <= rate_limit_N_per_s T on the force f the actuator
//   delivers from the demands u through its lag (an ideal actuator's limits and lag), and
//   a semi-active damper's range, u = -c v with c in [c_min, c_max] at the relative velocity v
//   predicted for each period (the previous solution's trajectory; the measured v for the
//   first period).
// The prediction is the LQR's design model (the plant relative to the road, the Wk filter's
// states with weighting = "wk") held over each period (zero-order hold, exact), the road
// velocity predicted as 0 (its mean); its state is the LQR's (DesignStates: the full state, or
// the LQG's Kalman estimate). The QP is condensed (the forces are the variables) and solved by
// AdmmQp (qp.hpp), warm-started from the previous sample's solution shifted by one period. An
// ideal actuator's lag is in the prediction (the force held over the period that ended is the
// lag's state); a semi-active damper's lag is not. The stage cost is the LQR's integrand times the
// period (the rectangle rule) and the horizon ends with the continuous LQR's cost-to-go, so
// without an active constraint or lag the plan is close to the LQR, not its exact sampled twin
// (Mpc.UnconstrainedIsTheLqr: within 2%; 0.4% lower a_w on the paper car).
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "ridelab/control/lqr.hpp"
#include "ridelab/control/qp.hpp"

namespace ridelab::control {

struct MpcLimits {
  /// An ideal actuator's first-order lag [s] (0: none), as it steps it: f_k = f_k-1 +
  /// (1 - exp(-T / time_constant_s)) (u_k - f_k-1), held over period k.
  double time_constant_s = 0;
  double max_force_N = std::numeric_limits<double>::infinity();
  double rate_limit_N_per_s = std::numeric_limits<double>::infinity();
  /// A semi-active damper's range [N s/m]; both NaN: none.
  double damping_min_N_s_per_m = std::numeric_limits<double>::quiet_NaN();
  double damping_max_N_s_per_m = std::numeric_limits<double>::quiet_NaN();
  bool semi_active() const noexcept { return damping_max_N_s_per_m == damping_max_N_s_per_m; }
};

struct MpcSpec {
  LqrSpec design;
  std::size_t horizon = 20;  ///< periods
  /// Throws FieldError naming the key (the LQR's, "horizon").
  void validate() const;
};

/// What every actuator's instance shares (designed once per run, BuildContext::mpc_cache): the
/// LQR law it predicts with, the condensed QP. Each instance solves the QP over every actuator's
/// forces and applies its own.
struct MpcLaw {
  std::shared_ptr<const LqrLaw> lqr;
  MpcLimits limits;
  std::size_t horizon = 0, actuators = 0;
  double period_s = 0, force_scale_N = 1000, cost_scale = 1;
  Eigen::MatrixXd Sx, Su;    ///< the predicted states [x0..xN] = Sx x0 + Su F (F the forces)
  Eigen::MatrixXd Lf, Mf;    ///< the delivered forces F = Lf f_prev + Mf U through the lag
  Eigen::MatrixXd Fs, Ff;    ///< q = Fs x0 + Ff f_prev (scaled)
  Eigen::MatrixXd velocity;  ///< per actuator, the relative velocity's row over the states
  std::vector<std::size_t> velocity_signals;  ///< per actuator, into the plant's signals
  bool force_rows = false, rate_rows = false;
  std::shared_ptr<const AdmmQp> qp;
};

/// Designs the law (the LQR's design_lqr, then the prediction and the QP). Throws FieldError
/// (a key), std::invalid_argument (a nonlinear plant), linalg::SolveError.
std::shared_ptr<const MpcLaw> design_mpc(const model::MechanicalPlant& plant, const MpcSpec& spec,
                                         const MpcLimits& limits, double controller_rate_hz,
                                         double road_intensity_m2_s3);

class Mpc final : public Controller {
 public:
  Mpc(std::shared_ptr<const MpcLaw> law, std::size_t actuator);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  /// Samples whose QP did not converge within its iteration limit (its last iterate was used,
  /// within the bounds); the evaluation's mpc_unconverged_samples.
  std::size_t unconverged_samples() const noexcept { return unconverged_; }
  Diagnostics diagnostics() const override { return {0, nullptr, unconverged_}; }

 private:
  std::shared_ptr<const MpcLaw> law_;
  std::size_t actuator_;
  DesignStates states_;
  Eigen::VectorXd v_, y_;   // the previous solution (scaled) and multipliers
  Eigen::VectorXd u_prev_;  // the forces of the period that ended [N]
  bool warm_ = false;
  std::size_t unconverged_ = 0;
};

}  // namespace ridelab::control
