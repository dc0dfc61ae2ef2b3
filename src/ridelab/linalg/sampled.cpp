#include "ridelab/linalg/sampled.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

namespace ridelab::linalg {

using Eigen::Index;
using Eigen::MatrixXd;

Held zero_order_hold(const MatrixXd& A, const MatrixXd& B, double T) {
  const Index n = A.rows(), m = B.cols();
  MatrixXd aug = MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = A * T;
  aug.topRightCorner(n, m) = B * T;
  const MatrixXd e = aug.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

MatrixXd held_noise_covariance(const MatrixXd& A, const MatrixXd& GWG, double T) {
  const Index n = A.rows();
  MatrixXd vl = MatrixXd::Zero(2 * n, 2 * n);
  vl.topLeftCorner(n, n) = -A * T;
  vl.topRightCorner(n, n) = GWG * T;
  vl.bottomRightCorner(n, n) = A.transpose() * T;
  const MatrixXd v = vl.exp();
  MatrixXd q = v.bottomRightCorner(n, n).transpose() * v.topRightCorner(n, n);
  return (q + q.transpose()) / 2;
}

double spectral_radius(const MatrixXd& M) {
  if (M.size() == 0) return 0;
  Eigen::EigenSolver<MatrixXd> es(M, false);
  double r = 0;
  for (const auto& l : es.eigenvalues())
    r = std::max(r, std::abs(l));
  return r;
}

}  // namespace ridelab::linalg
