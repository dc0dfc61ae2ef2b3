// The QP solver of the MPC reference (control/qp.hpp): on random convex QPs with bounds and
// general constraints its answer satisfies the optimality (KKT) conditions to the tolerance it
// was asked for, an unconstrained QP gives P's solve, and a warm start from the answer converges
// at once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ridelab/control/qp.hpp"

namespace ridelab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Qp {
  MatrixXd P, A;
  VectorXd q, l, u;
};

Qp random_qp(std::mt19937_64& rng, int n, int m) {
  std::normal_distribution<double> g;
  Qp p;
  MatrixXd L(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      L(i, j) = g(rng);
  p.P = L * L.transpose() + 0.1 * MatrixXd::Identity(n, n);
  p.A.resize(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j)
      p.A(i, j) = g(rng);
  p.q.resize(n);
  for (int i = 0; i < n; ++i)
    p.q[i] = 3 * g(rng);
  // bounds around A x0 for a random x0: feasible, with rows active or not at the minimiser
  VectorXd x0(n);
  for (int i = 0; i < n; ++i)
    x0[i] = 0.3 * g(rng);
  const VectorXd c = p.A * x0;
  p.l.resize(m);
  p.u.resize(m);
  for (int i = 0; i < m; ++i) {
    const double w = 0.2 + std::fabs(g(rng));
    p.l[i] = i % 5 == 4 ? -kInf : c[i] - w;  // some one-sided rows
    p.u[i] = c[i] + w;
  }
  return p;
}

TEST(AdmmQp, AnswersSatisfyTheOptimalityConditions) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 20, m = 1 + (trial * 7) % 30;
    const Qp p = random_qp(rng, n, m);
    control::AdmmQp::Settings s;
    s.eps_abs = s.eps_rel = 1e-9;
    s.max_iterations = 200000;
    const control::AdmmQp qp(p.P, p.A, s);
    const auto r = qp.solve(p.q, p.l, p.u);
    ASSERT_TRUE(r.converged) << "trial " << trial << ": " << r.primal_residual << " "
                             << r.dual_residual;
    const VectorXd Ax = p.A * r.x;
    const double scale = 1 + p.q.cwiseAbs().maxCoeff();
    // stationarity and feasibility
    EXPECT_LT((p.P * r.x + p.q + p.A.transpose() * r.y).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << trial;
    for (int i = 0; i < m; ++i) {
      EXPECT_GE(Ax[i], p.l[i] - 1e-6) << trial << " row " << i;
      EXPECT_LE(Ax[i], p.u[i] + 1e-6) << trial << " row " << i;
      // complementary slackness: a row pushes only from the bound it is on
      if (r.y[i] > 1e-6) EXPECT_NEAR(Ax[i], p.u[i], 1e-5) << trial << " row " << i;
      if (r.y[i] < -1e-6) EXPECT_NEAR(Ax[i], p.l[i], 1e-5) << trial << " row " << i;
    }
    // a warm start from the answer: converged at the first check
    const auto again = qp.solve(p.q, p.l, p.u, &r.x, &r.y);
    EXPECT_TRUE(again.converged);
    EXPECT_LE(again.iterations, 10) << trial;
  }
}

TEST(AdmmQp, WithoutActiveConstraintsItIsTheLinearSolve) {
  std::mt19937_64 rng(9);
  const Qp p = random_qp(rng, 8, 4);
  const VectorXd free = -p.P.ldlt().solve(p.q);
  const VectorXd wide = VectorXd::Constant(4, 1e6);
  control::AdmmQp::Settings s;
  s.eps_abs = s.eps_rel = 1e-10;
  s.max_iterations = 100000;
  const auto r = control::AdmmQp(p.P, p.A, s).solve(p.q, -wide, wide);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.x - free).cwiseAbs().maxCoeff(), 1e-7 * (1 + free.cwiseAbs().maxCoeff()));
}

TEST(AdmmQp, BadSizesAreRefused) {
  EXPECT_THROW(control::AdmmQp(MatrixXd::Identity(2, 2), MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  const control::AdmmQp qp(MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2));
  EXPECT_THROW(qp.solve(VectorXd::Zero(3), VectorXd::Zero(2), VectorXd::Zero(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ridelab
