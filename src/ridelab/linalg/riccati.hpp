#pragma once
// The matrix equations of optimal control, solved by SLICOT (Debian's libslicot-dev: the
// library behind Octave's control package and python-control), not by hand:
//   care:      the continuous algebraic Riccati equation of LQR (SLICOT SB02OD),
//   lyapunov:  the continuous Lyapunov equation of a covariance (SLICOT SB03MD),
//   discrete_lyapunov: the discrete one (Stein equation) of a sampled loop (SB03MD, DICO = 'D'),
//   kalman:    the steady-state Kalman-Bucy filter (the dual Riccati equation, SB02OD).
// Every function checks its sizes (std::invalid_argument naming the matrix and the size it
// should have: a programming error) and finiteness (SolveError naming the entry, 0-based), and
// throws SolveError with the reason when there is no solution: "the pair (A, B) is not
// stabilisable: the mode at s = 1 is not controllable from B", "R is singular", "A is not stable
// (...): the covariance does not exist", or the failure SLICOT reported. Weights (Q, R, Qn, Rn)
// are symmetrised, (M + M') / 2, and so are the results.
#include <stdexcept>

#include <Eigen/Dense>

namespace ridelab::linalg {

class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The stabilising solution X of  A'X + XA - (XB + N) R^-1 (B'X + N') + Q = 0
/// and the LQR gain K = R^-1 (B'X + N'): u = -K x minimises the integral of
/// x'Qx + 2x'Nu + u'Ru. A n x n, B n x m, Q n x n symmetric, R m x m symmetric positive
/// definite, N n x m (empty: zero). As Octave's lqr(A, B, Q, R, N) / care; m >= 1.
/// SB02OD's X (generalised Schur method, SORT = 'S') is refined by Newton steps on the residual
/// (one SB03MD Lyapunov solve each), so the residual is at rounding level even where the problem
/// is ill conditioned (a tiny force weight). Throws SolveError unless every eigenvalue of
/// A - B K is in the open left half plane.
struct CareSolution {
  Eigen::MatrixXd X;                   ///< n x n, symmetric
  Eigen::MatrixXd K;                   ///< m x n
  Eigen::VectorXcd closed_loop_poles;  ///< eig(A - B K)
};
CareSolution care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = {});

/// P with  A P + P A' + Q = 0  for a stable A (all eigenvalues in the open left half plane) and
/// Q symmetric: the steady-state covariance of x' = A x + w, E[w(t) w(s)'] = Q delta(t - s).
/// As Octave's lyap(A, Q). Throws SolveError when A is not stable (an eigenvalue with real part
/// >= 0), or so close to it that SLICOT reports A and -A' as sharing an eigenvalue.
Eigen::MatrixXd lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// P with  F P F' - P + Q = 0  for a stable F (all eigenvalues inside the unit circle) and Q
/// symmetric: the steady-state covariance of x[n+1] = F x[n] + w[n], E[w w'] = Q. As Octave's
/// dlyap(F, Q). Throws SolveError when F is not stable, or too close to it.
Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q);

/// The steady-state Kalman-Bucy filter of  x' = A x + G w,  y = C x + v,
/// E[w w'] = Qn, E[v v'] = Rn, E[w v'] = Nn (all as intensities; Nn empty: zero):
/// x^' = A x^ + L (y - C x^) with L = (P C' + G Nn) Rn^-1, P the error covariance.
/// A n x n, G n x g, C p x n (p >= 1), Qn g x g, Rn p x p positive definite, Nn g x p.
/// Solved as the dual regulator, care(A', C', G Qn G', Rn, G Nn): P = X, L = K'; A - L C is
/// stable, or SolveError ("the pair (C, A) is not detectable: ...", "Rn is singular").
/// As Octave's kalman / lqe(A, G, C, Qn, Rn, Nn).
struct KalmanSolution {
  Eigen::MatrixXd L;  ///< n x p
  Eigen::MatrixXd P;  ///< n x n
};
KalmanSolution kalman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C,
                      const Eigen::MatrixXd& Qn, const Eigen::MatrixXd& Rn,
                      const Eigen::MatrixXd& Nn = {});

}  // namespace ridelab::linalg
