#pragma once
// A small dense convex QP, as a model-predictive controller solves one per controller period:
//   minimise 1/2 x'Px + q'x  subject to  l <= A x <= u
// by the alternating direction method of multipliers of OSQP (Stellato, Banjac, Goulart,
// Bemporad, Boyd, "OSQP: an operator splitting solver for quadratic programs", Math. Prog.
// Comp. 2020), dense on Eigen: P + sigma I + rho A'A is factored once, so that an iteration is
// two matrix-vector products and one triangular solve pair. Debian 12 packages no QP solver a
// C++ controller can call at 1 kHz (OSQP, qpOASES and HPIPM are not in it; Ipopt, an interior
// point NLP solver, is the test's reference, tests/control/qp_ipopt_test.cpp).
#include <Eigen/Dense>

namespace ridelab::control {

class AdmmQp {
 public:
  struct Settings {
    double rho = 0.1, sigma = 1e-6, alpha = 1.6;
    double eps_abs = 1e-7, eps_rel = 1e-7;
    int max_iterations = 4000;
  };
  struct Result {
    Eigen::VectorXd x, y;  ///< the solution and the constraints' multipliers
    int iterations = 0;
    bool converged = false;
    double primal_residual = 0, dual_residual = 0;  ///< infinity norms at the end
  };
  /// P n x n symmetric positive semidefinite, A m x n. Throws std::invalid_argument for sizes
  /// that do not fit or a factorisation that fails (P not positive semidefinite).
  AdmmQp(const Eigen::MatrixXd& P, const Eigen::MatrixXd& A, Settings settings);
  explicit AdmmQp(const Eigen::MatrixXd& P, const Eigen::MatrixXd& A) : AdmmQp(P, A, Settings{}) {}
  /// Solves for this q, l, u (l <= u; +-infinity for a free side), from x0 and y0 when given
  /// (warm start; else zeros).
  Result solve(const Eigen::VectorXd& q, const Eigen::VectorXd& l, const Eigen::VectorXd& u,
               const Eigen::VectorXd* x0 = nullptr, const Eigen::VectorXd* y0 = nullptr) const;
  Eigen::Index variables() const noexcept { return P_.rows(); }
  Eigen::Index constraints() const noexcept { return A_.rows(); }

 private:
  Eigen::MatrixXd P_, A_;
  Settings s_;
  Eigen::LLT<Eigen::MatrixXd> kkt_;
};

}  // namespace ridelab::control
