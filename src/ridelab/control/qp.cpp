#include "ridelab/control/qp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ridelab::control {

using Eigen::MatrixXd;
using Eigen::VectorXd;

AdmmQp::AdmmQp(const MatrixXd& P, const MatrixXd& A, Settings settings)
    : P_(P), A_(A), s_(settings) {
  if (P.rows() != P.cols() || A.cols() != P.rows())
    throw std::invalid_argument("AdmmQp: P must be n x n and A m x n");
  if (!(s_.rho > 0) || !(s_.sigma > 0) || !(s_.alpha > 0 && s_.alpha < 2))
    throw std::invalid_argument("AdmmQp: rho and sigma must be > 0, alpha in (0, 2)");
  const MatrixXd K =
      P_ + s_.sigma * MatrixXd::Identity(P.rows(), P.rows()) + s_.rho * A_.transpose() * A_;
  kkt_.compute(K);
  if (kkt_.info() != Eigen::Success)
    throw std::invalid_argument("AdmmQp: P + sigma I + rho A'A is not positive definite");
}

AdmmQp::Result AdmmQp::solve(const VectorXd& q, const VectorXd& l, const VectorXd& u,
                             const VectorXd* x0, const VectorXd* y0) const {
  const Eigen::Index n = P_.rows(), m = A_.rows();
  if (q.size() != n || l.size() != m || u.size() != m)
    throw std::invalid_argument("AdmmQp::solve: q, l, u do not fit P and A");
  Result r;
  r.x = x0 && x0->size() == n ? *x0 : VectorXd::Zero(n);
  r.y = y0 && y0->size() == m ? *y0 : VectorXd::Zero(m);
  VectorXd z = (A_ * r.x).cwiseMax(l).cwiseMin(u);
  const double rho = s_.rho, sigma = s_.sigma, alpha = s_.alpha;
  const auto inf_norm = [](const VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; };
  for (int k = 1; k <= s_.max_iterations; ++k) {
    const VectorXd x_tilde = kkt_.solve(sigma * r.x - q + A_.transpose() * (rho * z - r.y));
    const VectorXd z_tilde = A_ * x_tilde;
    const VectorXd x_next = alpha * x_tilde + (1 - alpha) * r.x;
    const VectorXd z_relaxed = alpha * z_tilde + (1 - alpha) * z;
    const VectorXd z_next = (z_relaxed + r.y / rho).cwiseMax(l).cwiseMin(u);
    r.y += rho * (z_relaxed - z_next);
    r.x = x_next;
    z = z_next;
    r.iterations = k;
    // the residuals every 10 iterations (and at the last)
    if (k % 10 != 0 && k != s_.max_iterations) continue;
    const VectorXd Ax = A_ * r.x, Px = P_ * r.x, Aty = A_.transpose() * r.y;
    r.primal_residual = inf_norm(Ax - z);
    r.dual_residual = inf_norm(Px + q + Aty);
    const double eps_primal = s_.eps_abs + s_.eps_rel * std::max(inf_norm(Ax), inf_norm(z));
    const double eps_dual =
        s_.eps_abs + s_.eps_rel * std::max({inf_norm(Px), inf_norm(Aty), inf_norm(q)});
    if (r.primal_residual <= eps_primal && r.dual_residual <= eps_dual) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace ridelab::control
