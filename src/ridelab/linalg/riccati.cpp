#include "ridelab/linalg/riccati.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ridelab/field_error.hpp"

// SLICOT's Fortran 77 entry points (gfortran's convention: every argument by reference, INTEGER
// and LOGICAL 4 bytes, the length of each CHARACTER argument appended as a size_t).
extern "C" {
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, double* q,
             const int* ldq, double* r, const int* ldr, double* l, const int* ldl, double* rcond,
             double* x, const int* ldx, double* alfar, double* alfai, double* beta, double* s,
             const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
             std::size_t, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
             double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
             double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
             double* dwork, const int* ldwork, int* info, std::size_t, std::size_t, std::size_t,
             std::size_t);
}

namespace ridelab::linalg {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

std::string dims(const MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

void require_size(const char* fn, const char* name, const MatrixXd& M, Index rows, Index cols,
                  const char* as) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(std::string(fn) + ": " + name + " is " + dims(M) + ", expected " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " (" + as +
                                ")");
}

void require_finite(const char* fn, const char* name, const MatrixXd& M) {
  for (Index j = 0; j < M.cols(); ++j)
    for (Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j)))
        throw SolveError(std::string(fn) + ": " + name + "(" + std::to_string(i) + ", " +
                         std::to_string(j) + ") is " + shown_number(M(i, j)) +
                         ": the matrices must be finite");
}

int fortran_int(Index v) {
  if (v > std::numeric_limits<int>::max() / 64)
    throw std::invalid_argument("linalg: matrix dimension " + std::to_string(v) + " too large");
  return static_cast<int>(v);
}

std::string shown(std::complex<double> z) {
  if (z.imag() == 0) return shown_number(z.real());
  return shown_number(z.real()) + (z.imag() < 0 ? "-" : "+") + shown_number(std::abs(z.imag())) +
         "i";
}

MatrixXd symmetric(const MatrixXd& M) {
  return 0.5 * (M + M.transpose());
}

/// SB03MD for the continuous Lyapunov equation  op(A)' X + X op(A) = C  (op(A) = A for
/// trana 'N', A' for 'T'): C is overwritten by X (already divided by SLICOT's scale), the
/// eigenvalues of A land in wr + i wi. Returns SLICOT's INFO.
struct Sb03md {
  int info = 0;
  double scale = 0;
  std::vector<double> wr, wi;
};
Sb03md sb03md(const MatrixXd& A, MatrixXd& C, const char* trana, const char* dico = "C") {
  const int n = fortran_int(A.rows()), ld = std::max(1, n);
  MatrixXd a = A, u(A.rows(), A.rows());
  Sb03md r;
  r.wr.resize(static_cast<std::size_t>(n));
  r.wi.resize(static_cast<std::size_t>(n));
  std::vector<int> iwork(1);  // not referenced for JOB = 'X'
  // the documented minimum (Debian's SLICOT 5.0 predates SB03MD's workspace query), then room
  const int ldwork = std::max({1, n * n, 3 * n}) + 64 * n;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  double sep = 0, ferr = 0;
  sb03md_(dico, "X", "N", trana, &n, a.data(), &ld, u.data(), &ld, C.data(), &ld, &r.scale, &sep,
          &ferr, r.wr.data(), r.wi.data(), iwork.data(), dwork.data(), &ldwork, &r.info, 1, 1, 1,
          1);
  if (r.info < 0)  // an argument SLICOT rejected: our call is wrong, not the user's matrices
    throw std::logic_error("SLICOT SB03MD rejected argument " + std::to_string(-r.info));
  if (r.info == 0 && r.scale > 0) C /= r.scale;
  return r;
}

/// What the messages call the matrices: care speaks of (A, B), kalman of the dual (C, A).
struct Wording {
  const char* fn;
  const char* R;
  const char* not_stabilisable;  ///< "the pair (A, B) is not stabilisable"
  const char* mode_unreached;    ///< "is not controllable from B"
  const char* axis_mode;         ///< "(Q, A) has an unobservable mode on the imaginary axis"
};

constexpr Wording care_wording{"care", "R", "the pair (A, B) is not stabilisable",
                               "is not controllable from B",
                               "the weight Q (less N R^-1 N') does not see a mode of "
                               "A - B R^-1 N' on the imaginary axis"};
constexpr Wording kalman_wording{"kalman", "Rn", "the pair (C, A) is not detectable",
                                 "is not observable from y = C x",
                                 "the process noise G w (less its part correlated with v) does "
                                 "not reach a mode of A on the imaginary axis"};

/// R positive definite, or SolveError: the gain needs R^-1.
void require_positive_definite(const Wording& w, const MatrixXd& R) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(R, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd ev = es.eigenvalues();  // ascending
  const double largest = ev.cwiseAbs().maxCoeff();
  const double tol =
      100.0 * static_cast<double>(R.rows()) * std::numeric_limits<double>::epsilon() * largest;
  const std::string fn = w.fn;
  if (std::abs(ev(0)) <= tol)
    throw SolveError(fn + ": " + w.R + " is singular (eigenvalues from " + shown_number(ev(0)) +
                     " to " + shown_number(ev(ev.size() - 1)) +
                     "): the gain needs its inverse; give every input a positive weight");
  if (ev(0) < 0)
    throw SolveError(fn + ": " + w.R + " is not positive definite (smallest eigenvalue " +
                     shown_number(ev(0)) + ")");
}

/// The reason a stabilising solution does not exist, when it can be named: an unstable or
/// marginal mode of A that B does not reach (PBH test), or a mode on the imaginary axis that the
/// weight does not see. Empty when neither is found.
std::string diagnose(const Wording& w, const MatrixXd& A, const MatrixXd& B, const MatrixXd& Qt,
                     const MatrixXd& At) {
  const Index n = A.rows();
  const double a_norm = std::max(A.norm(), std::numeric_limits<double>::min());
  // controllability is blind to a scaling of B: bring it to A's size so that one tolerance fits
  const MatrixXd Bs = B.norm() > 0 ? MatrixXd(B * (a_norm / B.norm())) : B;
  const double tol = 1e-9 * a_norm;
  const Eigen::EigenSolver<MatrixXd> ea(A, false);
  for (Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = ea.eigenvalues()(k);
    if (lambda.real() < -tol) continue;
    Eigen::MatrixXcd pbh(n, n + Bs.cols());
    pbh.leftCols(n) = A.cast<std::complex<double>>();
    pbh.leftCols(n).diagonal().array() -= lambda;
    pbh.rightCols(Bs.cols()) = Bs.cast<std::complex<double>>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pbh);
    if (svd.singularValues()(n - 1) <= tol)
      return std::string(w.not_stabilisable) + ": the mode at s = " + shown(lambda) + " " +
             w.mode_unreached;
  }
  const double q_norm = Qt.norm();
  const Eigen::EigenSolver<MatrixXd> et(At, true);
  for (Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = et.eigenvalues()(k);
    if (std::abs(lambda.real()) > tol) continue;
    const Eigen::VectorXcd v = et.eigenvectors().col(k);
    if ((Qt.cast<std::complex<double>>() * v).norm() <= 1e-9 * std::max(q_norm, 1e-300) * v.norm())
      return std::string(w.axis_mode) + " (s = " + shown(lambda) + ")";
  }
  return {};
}

const char* sb02od_reason(int info) {
  switch (info) {
    case 1:
      return "the extended Hamiltonian pencil is singular";
    case 2:
      return "the QZ algorithm failed to converge";
    case 3:
      return "reordering the generalised eigenvalues failed";
    case 4:
      return "after reordering, rounding moved eigenvalues across the imaginary axis (the "
             "Hamiltonian has eigenvalues on or very near it)";
    case 5:
      return "the Hamiltonian pencil has eigenvalues on the imaginary axis";
    case 6:
      return "the stable deflating subspace does not give a solution (U1 singular)";
    default:
      return "unknown failure";
  }
}

/// A'X + XA - (XB + N) R^-1 (B'X + N') + Q = 0 by SB02OD, for care and (dually) kalman. The
/// arguments are checked for size and finiteness by the callers; Q and R symmetric.
CareSolution solve_care(const Wording& w, const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                        const MatrixXd& R, const MatrixXd& N) {
  const Index n = A.rows(), m = B.cols();
  const std::string fn = w.fn;
  require_positive_definite(w, R);

  CareSolution sol;
  if (n == 0) {
    sol.K.resize(m, 0);
    return sol;
  }
  const bool cross = N.size() > 0 && N.cwiseAbs().maxCoeff() > 0;

  const int ni = fortran_int(n), mi = fortran_int(m), pi = 0;
  const int ld_n = std::max(1, ni), ld_m = std::max(1, mi), ld_2n = 2 * ni,
            ld_s = std::max(1, 2 * ni + mi);
  MatrixXd a = A, b = B, q = Q, r = R;
  MatrixXd l = cross ? N : MatrixXd::Zero(1, 1);
  const int ld_l = cross ? ld_n : 1;
  MatrixXd x(n, n), s(ld_s, ld_s), t(ld_s, ld_s), u(ld_2n, ld_2n);
  std::vector<double> alfar(static_cast<std::size_t>(2 * n)),
      alfai(static_cast<std::size_t>(2 * n)), beta(static_cast<std::size_t>(2 * n));
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, mi, 2 * ni})));
  std::vector<int> bwork(static_cast<std::size_t>(2 * n));
  // SB02OD has no workspace query: the documented minimum, then room for blocked QZ.
  const int ldwork = std::max({14 * ni + 23, 16 * ni, 2 * ni + mi, 3 * mi}) + 64 * (2 * ni + mi);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  const double tol = 0;  // SLICOT's default, machine epsilon
  double rcond = 0;
  int info = 0;
  sb02od_("C", "B", "N", "U", cross ? "N" : "Z", "S", &ni, &mi, &pi, a.data(), &ld_n, b.data(),
          &ld_n, q.data(), &ld_n, r.data(), &ld_m, l.data(), &ld_l, &rcond, x.data(), &ld_n,
          alfar.data(), alfai.data(), beta.data(), s.data(), &ld_s, t.data(), &ld_s, u.data(),
          &ld_2n, &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  if (info < 0)  // an argument SLICOT rejected: our call is wrong, not the user's matrices
    throw std::logic_error(fn + ": SLICOT SB02OD rejected argument " + std::to_string(-info));

  const MatrixXd Nz = cross ? N : MatrixXd::Zero(n, m);
  const Eigen::LLT<MatrixXd> r_chol(R);
  // for the diagnosis: the problem with the cross term removed, u = v - R^-1 N' x
  const auto fail = [&](const std::string& slicot_reason) -> SolveError {
    const MatrixXd At = A - B * r_chol.solve(Nz.transpose());
    const MatrixXd Qt = symmetric(Q - Nz * r_chol.solve(Nz.transpose()));
    const std::string why = diagnose(w, A, B, Qt, At);
    if (!why.empty()) return SolveError(fn + ": " + why + " (" + slicot_reason + ")");
    return SolveError(fn + ": no stabilising solution: " + slicot_reason);
  };
  if (info > 0)
    throw fail(std::string("SLICOT SB02OD: ") + sb02od_reason(info) +
               ", INFO = " + std::to_string(info));
  if (!x.allFinite()) throw fail("SLICOT SB02OD returned a non-finite X");

  const auto closed_loop_check = [&](const CareSolution& c) {
    double worst = -std::numeric_limits<double>::infinity();
    std::complex<double> worst_pole;
    for (Index k = 0; k < n; ++k)
      if (c.closed_loop_poles(k).real() >= worst) {
        worst = c.closed_loop_poles(k).real();
        worst_pole = c.closed_loop_poles(k);
      }
    if (!(worst < 0))
      throw fail("the solution found does not stabilise the loop: a closed-loop pole at s = " +
                 shown(worst_pole));
  };
  const auto finish = [&](MatrixXd X) {
    CareSolution c;
    c.X = std::move(X);
    c.K = r_chol.solve(B.transpose() * c.X + Nz.transpose());
    c.closed_loop_poles = Eigen::EigenSolver<MatrixXd>(A - B * c.K, false).eigenvalues();
    return c;
  };
  // the residual relative to the size of its terms
  const auto residual = [&](const CareSolution& c, MatrixXd* F) {
    const MatrixXd XBN = c.X * B + Nz;
    const MatrixXd quad = XBN * c.K;
    const MatrixXd AX = A.transpose() * c.X;
    *F = AX + AX.transpose() - quad + Q;
    const double size = 2 * AX.norm() + quad.norm() + Q.norm();
    return size > 0 ? F->norm() / size : F->norm();
  };

  sol = finish(symmetric(x));
  closed_loop_check(sol);
  // SB02OD's X is as accurate as the problem's conditioning allows the Schur method (3.7e-7
  // relative on the quarter car with a tiny force weight): Newton's method in defect-correction
  // form takes it to rounding level, each step one Lyapunov equation of the stable closed loop,
  //   (A - B K)' D + D (A - B K) = -res(X),  X <- X + D.
  MatrixXd F;
  double res = residual(sol, &F);
  for (int step = 0; step < 4 && res > 8 * std::numeric_limits<double>::epsilon(); ++step) {
    MatrixXd D = -symmetric(F);
    const Sb03md ly = sb03md(A - B * sol.K, D, "N");
    if (ly.info != 0 || !D.allFinite()) break;
    CareSolution next = finish(symmetric(sol.X + D));
    MatrixXd F_next;
    const double res_next = residual(next, &F_next);
    if (!(res_next < res)) break;
    const bool converging = res_next < 0.5 * res;
    sol = std::move(next);
    F = std::move(F_next);
    res = res_next;
    if (!converging) break;
  }
  closed_loop_check(sol);
  return sol;
}

}  // namespace

CareSolution care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  const MatrixXd& N) {
  const Index n = A.rows(), m = B.cols();
  require_size("care", "A", A, n, n, "square");
  require_size("care", "B", B, n, m, "n rows, as A");
  if (m == 0) throw std::invalid_argument("care: B has no columns: no input to design a gain for");
  require_size("care", "Q", Q, n, n, "as A");
  require_size("care", "R", R, m, m, "m x m, m the columns of B");
  if (N.size() > 0 || N.rows() > 0 || N.cols() > 0)
    require_size("care", "N", N, n, m, "as B, or empty");
  require_finite("care", "A", A);
  require_finite("care", "B", B);
  require_finite("care", "Q", Q);
  require_finite("care", "R", R);
  require_finite("care", "N", N);
  return solve_care(care_wording, A, B, symmetric(Q), symmetric(R), N);
}

MatrixXd lyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const Index n = A.rows();
  require_size("lyapunov", "A", A, n, n, "square");
  require_size("lyapunov", "Q", Q, n, n, "as A");
  require_finite("lyapunov", "A", A);
  require_finite("lyapunov", "Q", Q);
  if (n == 0) return MatrixXd(0, 0);

  // SB03MD solves op(A)' X + X op(A) = scale C; op(A) = A' (TRANA = 'T') makes it
  // A X + X A' = scale C, so C = -Q and P = X / scale.
  MatrixXd P = -symmetric(Q);
  const Sb03md r = sb03md(A, P, "T");
  if (r.info > 0 && r.info <= n)
    throw SolveError(
        "lyapunov: the QR algorithm failed to find the eigenvalues of A (SLICOT "
        "SB03MD, INFO = " +
        std::to_string(r.info) + ")");
  for (std::size_t k = 0; k < r.wr.size(); ++k)
    if (!(r.wr[k] < 0))
      throw SolveError("lyapunov: A is not stable (an eigenvalue at s = " +
                       shown({r.wr[k], r.wi[k]}) + "): the covariance does not exist");
  if (r.info == n + 1)
    throw SolveError(
        "lyapunov: A and -A' have (nearly) common eigenvalues: A is too close to "
        "instability for the covariance to be computed (SLICOT SB03MD, INFO = " +
        std::to_string(r.info) + ")");
  if (!(r.scale > 0) || !P.allFinite())
    throw SolveError("lyapunov: the covariance overflows (SLICOT SB03MD scale " +
                     shown_number(r.scale) + ")");
  return symmetric(P);
}

MatrixXd discrete_lyapunov(const MatrixXd& F, const MatrixXd& Q) {
  const Index n = F.rows();
  require_size("discrete_lyapunov", "F", F, n, n, "square");
  require_size("discrete_lyapunov", "Q", Q, n, n, "as F");
  require_finite("discrete_lyapunov", "F", F);
  require_finite("discrete_lyapunov", "Q", Q);
  if (n == 0) return MatrixXd(0, 0);
  // SB03MD with DICO = 'D' solves op(A)' X op(A) - X = scale C; op(A) = F' (TRANA = 'T') makes
  // it F X F' - X = scale C, so C = -Q and P = X / scale.
  MatrixXd P = -symmetric(Q);
  const Sb03md r = sb03md(F, P, "T", "D");
  if (r.info > 0 && r.info <= n)
    throw SolveError(
        "discrete_lyapunov: the QR algorithm failed to find the eigenvalues of F (SLICOT "
        "SB03MD, INFO = " +
        std::to_string(r.info) + ")");
  for (std::size_t k = 0; k < r.wr.size(); ++k)
    if (!(std::hypot(r.wr[k], r.wi[k]) < 1))
      throw SolveError(
          "discrete_lyapunov: F is not stable (an eigenvalue at z = " + shown({r.wr[k], r.wi[k]}) +
          ", on or outside the unit circle): the covariance does not exist");
  if (r.info == n + 1)
    throw SolveError(
        "discrete_lyapunov: F has (nearly) reciprocal eigenvalues: F is too close to "
        "instability for the covariance to be computed (SLICOT SB03MD, INFO = " +
        std::to_string(r.info) + ")");
  if (!(r.scale > 0) || !P.allFinite())
    throw SolveError("discrete_lyapunov: the covariance overflows (SLICOT SB03MD scale " +
                     shown_number(r.scale) + ")");
  return symmetric(P);
}

KalmanSolution kalman(const MatrixXd& A, const MatrixXd& G, const MatrixXd& C, const MatrixXd& Qn,
                      const MatrixXd& Rn, const MatrixXd& Nn) {
  const Index n = A.rows(), g = G.cols(), p = C.rows();
  require_size("kalman", "A", A, n, n, "square");
  require_size("kalman", "G", G, n, g, "n rows, as A");
  require_size("kalman", "C", C, p, n, "n columns, as A");
  if (p == 0) throw std::invalid_argument("kalman: C has no rows: no measurement to filter");
  require_size("kalman", "Qn", Qn, g, g, "g x g, g the columns of G");
  require_size("kalman", "Rn", Rn, p, p, "p x p, p the rows of C");
  if (Nn.size() > 0 || Nn.rows() > 0 || Nn.cols() > 0)
    require_size("kalman", "Nn", Nn, g, p, "g x p, or empty");
  require_finite("kalman", "A", A);
  require_finite("kalman", "G", G);
  require_finite("kalman", "C", C);
  require_finite("kalman", "Qn", Qn);
  require_finite("kalman", "Rn", Rn);
  require_finite("kalman", "Nn", Nn);
  // the dual regulator: A -> A', B -> C', Q -> G Qn G', R -> Rn, N -> G Nn; then L = K'
  const MatrixXd Nd = Nn.size() > 0 ? MatrixXd(G * Nn) : MatrixXd();
  const CareSolution dual =
      solve_care(kalman_wording, A.transpose(), C.transpose(),
                 symmetric(G * symmetric(Qn) * G.transpose()), symmetric(Rn), Nd);
  return KalmanSolution{dual.K.transpose(), dual.X};
}

}  // namespace ridelab::linalg
