// The MPC's QP solver (control/qp.hpp) against Ipopt (Debian's coinor-libipopt-dev), an
// independent interior-point solver, on the same random convex QPs: the same minimiser and the
// same optimal cost to the tolerances both were asked for.
#include <gtest/gtest.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "ridelab/control/qp.hpp"

namespace ridelab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Ipopt::Index;
using Ipopt::Number;

// min 1/2 x'Px + q'x s.t. l <= A x <= u, dense, as an Ipopt NLP
class QpNlp : public Ipopt::TNLP {
 public:
  QpNlp(const MatrixXd& P, const VectorXd& q, const MatrixXd& A, const VectorXd& l,
        const VectorXd& u)
      : P_(P), q_(q), A_(A), l_(l), u_(u) {}
  VectorXd x;
  double f = 0;
  bool solved = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(P_.rows());
    m = static_cast<Index>(A_.rows());
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = -1e19;
      xu[i] = 1e19;
    }
    for (Index j = 0; j < m; ++j) {
      gl[j] = std::isinf(l_[j]) ? -1e19 : l_[j];
      gu[j] = std::isinf(u_[j]) ? 1e19 : u_[j];
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x0, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i)
      x0[i] = 0;
    return true;
  }
  bool eval_f(Index n, const Number* xv, bool, Number& obj) override {
    const Eigen::Map<const VectorXd> v(xv, n);
    obj = 0.5 * v.dot(P_ * v) + q_.dot(v);
    return true;
  }
  bool eval_grad_f(Index n, const Number* xv, bool, Number* g) override {
    const Eigen::Map<const VectorXd> v(xv, n);
    Eigen::Map<VectorXd>(g, n) = P_ * v + q_;
    return true;
  }
  bool eval_g(Index n, const Number* xv, bool, Index m, Number* g) override {
    const Eigen::Map<const VectorXd> v(xv, n);
    Eigen::Map<VectorXd>(g, m) = A_ * v;
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index k = 0;
    for (Index j = 0; j < m; ++j)
      for (Index i = 0; i < n; ++i, ++k) {
        if (values)
          values[k] = A_(j, i);
        else
          rows[k] = j, cols[k] = i;
      }
    return true;
  }
  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values)
          values[k] = obj_factor * P_(i, j);
        else
          rows[k] = i, cols[k] = j;
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* xv, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solved = status == Ipopt::SUCCESS;
    x = Eigen::Map<const VectorXd>(xv, n);
    f = obj;
  }

 private:
  MatrixXd P_;
  VectorXd q_;
  MatrixXd A_;
  VectorXd l_, u_;
};

TEST(AdmmQpAgainstIpopt, TheSameMinimiserOnRandomQps) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 15, m = 2 + (trial * 5) % 25;
    MatrixXd L(n, n), A(m, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        L(i, j) = g(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j)
        A(i, j) = g(rng);
    const MatrixXd P = L * L.transpose() + 0.1 * MatrixXd::Identity(n, n);
    VectorXd q(n), l(m), u(m), x0(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 3 * g(rng);
      x0[i] = 0.3 * g(rng);
    }
    const VectorXd c = A * x0;  // bounds around a feasible point
    for (int i = 0; i < m; ++i) {
      const double w = 0.2 + std::fabs(g(rng));
      l[i] = c[i] - w;
      u[i] = c[i] + w;
    }
    control::AdmmQp::Settings s;
    s.eps_abs = s.eps_rel = 1e-10;
    s.max_iterations = 200000;
    const auto mine = control::AdmmQp(P, A, s).solve(q, l, u);
    ASSERT_TRUE(mine.converged) << trial;

    Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(P, q, A, l, u);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-12);
    // the bounds as given: no relaxation, no violation beyond rounding
    app->Options()->SetNumericValue("bound_relax_factor", 0);
    app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
    app->Options()->SetStringValue("hessian_constant", "yes");
    app->Options()->SetStringValue("jac_c_constant", "yes");
    ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
    app->OptimizeTNLP(nlp);
    ASSERT_TRUE(nlp->solved) << trial;
    const double f_mine = 0.5 * mine.x.dot(P * mine.x) + q.dot(mine.x);
    EXPECT_NEAR(f_mine, nlp->f, 1e-7 * (1 + std::fabs(nlp->f))) << trial;
    EXPECT_LT((mine.x - nlp->x).cwiseAbs().maxCoeff(), 1e-5 * (1 + nlp->x.cwiseAbs().maxCoeff()))
        << trial;
  }
}

}  // namespace
}  // namespace ridelab
