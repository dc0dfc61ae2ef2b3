#pragma once
// Linear vehicle models in second-order form, and what follows from them: the state-space
// form and the modes. Every linear plant (the quarter car, the cargo quarter car, the half car)
// gives one of these; analysis (modes, frequency response, covariance, LQR) works on it without
// knowing the vehicle.
//
//   M q'' + C q' + K q = Bu u + Kw w + Cw w'
//
// q: the degrees of freedom (displacements in m, rotations in rad) from static equilibrium,
// u: one force per actuator [N], w: one road height per contact [m] (w': its rate [m/s]).
// The state is x = [q; q'] and x' = A x + B u + E [w; w'].
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ridelab::model {

struct MechanicalModel {
  std::vector<std::string> dofs;    ///< "body_m", "pitch_rad", "front_wheel_m", ...
  std::vector<std::string> labels;  ///< what motion of each dof is called ("bounce", "pitch")
  /// A length that turns each dof into metres for comparing mode shapes: 1 for a
  /// displacement, a lever arm (half the wheelbase) for a rotation.
  std::vector<double> shape_scale_m;
  /// The coordinates mode shapes are described in (n x n; empty: the dofs themselves). The
  /// cargo's row is its motion on its packaging (cargo minus the floor under it): goods that
  /// ride along with the body are not a "cargo" mode.
  Eigen::MatrixXd shape_coordinates;
  std::vector<std::string> actuators;  ///< "suspension", or "front" and "rear"
  std::vector<std::string> contacts;   ///< "" for the quarter cars, "front" and "rear"
  Eigen::MatrixXd M, C, K;             ///< n x n, M symmetric positive definite
  Eigen::MatrixXd Bu;                  ///< n x actuators
  Eigen::MatrixXd Kw, Cw;              ///< n x contacts
  std::size_t size() const noexcept { return dofs.size(); }
};

struct StateSpaceModel {
  std::vector<std::string>
      states;         ///< each dof, then each dof's rate ("body_m", ..., "body_m_rate")
  Eigen::MatrixXd A;  ///< 2n x 2n
  Eigen::MatrixXd B;  ///< 2n x actuators
  Eigen::MatrixXd E;  ///< 2n x 2 contacts: the heights, then the rates
};
StateSpaceModel state_space(const MechanicalModel& m);

/// One mode of the free vibration (u = 0, w = 0): a pair of eigenvalues lambda1, lambda2 of the
/// first-order form, read as an oscillator s^2 + 2 zeta wn s + wn^2 = (s - lambda1)(s - lambda2).
/// A complex pair lambda = -zeta wn +- j wn sqrt(1 - zeta^2) has wn = |lambda|; an overdamped
/// pair (two real eigenvalues of one motion) has wn = sqrt(lambda1 lambda2) and zeta > 1. These
/// are the damped system's modes: wn is not an eigenvalue of M^-1 K (the undamped system's,
/// which differ when the damping couples the dofs).
struct Mode {
  double frequency_hz = 0;         ///< natural frequency wn / 2 pi (0: a rigid mode)
  double damped_frequency_hz = 0;  ///< Im(lambda) / 2 pi (0: overdamped or rigid)
  double damping_ratio = 0;        ///< zeta = -(lambda1 + lambda2) / (2 wn); NaN for a rigid mode
  /// the dominant motion ("bounce", "pitch", "front wheel hop"); "rigid ..." for a mode without
  /// stiffness (wn = 0: a spring rate of 0)
  std::string shape;
  /// Each dof's share of the mode shape (|v_i| in shape_coordinates times its shape scale,
  /// normalised to sum 1; the cargo's share is its motion relative to the floor).
  std::vector<std::pair<std::string, double>> participation;
};
/// The modes sorted by frequency. A complex pair gives one mode; real eigenvalues (overdamped
/// or rigid motions) are paired by the likeness of their shapes, each pair one mode. A mode is
/// named by its dominant dof, or "A + B" when a second dof has at least half its share.
std::vector<Mode> modes(const MechanicalModel& m);

/// The largest |lambda| of the free system [rad/s]: what limits an explicit integrator's step.
double fastest_rate_rad_s(const MechanicalModel& m);
/// The least decay rate -Re(lambda) of the free system's decaying motions [1/s] (0 when none
/// decays): its slowest transient falls by e in 1 / this. For an overdamped mode it is the
/// slower of its two real eigenvalues, not its mean zeta wn.
double slowest_decay_per_s(const MechanicalModel& m);
/// RK4 is stable for |h lambda| up to about 2.8; ridelab asks for h |lambda| <= this, which
/// also keeps the stiffest mode resolved (a few steps per radian).
inline constexpr double kMaxRk4StepTimesRate = 2.0;

}  // namespace ridelab::model
