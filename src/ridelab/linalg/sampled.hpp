#pragma once
// A continuous linear system sampled with its input held over a period (zero-order hold), the
// white noise it is driven by over the same period (Van Loan), and the spectral radius a
// sampled loop is stable by: the control layer's digital filters and the analysis layer's
// exact covariances discretise the same way, here.
#include <Eigen/Dense>

namespace ridelab::linalg {

/// x+ = Phi x + Gamma u over T for x' = A x + B u, u held: both blocks of exp([A B; 0 0] T).
struct Held {
  Eigen::MatrixXd phi, gamma;
};
Held zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double period_s);

/// The covariance over T of the state that white noise G nu (E[nu nu'] = W delta) adds to
/// x' = A x: the integral of exp(A t) G W G' exp(A' t) dt over [0, T], by Van Loan's block
/// exponential, symmetrised. `GWG` is G W G'.
Eigen::MatrixXd held_noise_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& GWG,
                                      double period_s);

/// The largest |eigenvalue| of a square matrix (0 for an empty one): a sampled loop is stable
/// when it is below 1.
double spectral_radius(const Eigen::MatrixXd& M);

}  // namespace ridelab::linalg
