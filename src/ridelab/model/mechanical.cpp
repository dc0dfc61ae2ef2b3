#include "ridelab/model/mechanical.hpp"

#include <complex>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace ridelab::model {

StateSpaceModel state_space(const MechanicalModel& m) {
  const Eigen::Index n = static_cast<Eigen::Index>(m.size());
  if (m.M.rows() != n || m.M.cols() != n || m.C.rows() != n || m.K.rows() != n ||
      m.Bu.rows() != n || m.Kw.rows() != n || m.Cw.rows() != n || m.Kw.cols() != m.Cw.cols())
    throw std::logic_error("MechanicalModel: matrix sizes do not match the dofs");
  const Eigen::Index na = m.Bu.cols(), nc = m.Kw.cols();
  const Eigen::MatrixXd Minv = m.M.llt().solve(Eigen::MatrixXd::Identity(n, n));
  StateSpaceModel s;
  for (const auto& d : m.dofs)
    s.states.push_back(d);
  for (const auto& d : m.dofs)
    s.states.push_back(d + "_rate");
  s.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  s.A.topRightCorner(n, n).setIdentity();
  s.A.bottomLeftCorner(n, n) = -Minv * m.K;
  s.A.bottomRightCorner(n, n) = -Minv * m.C;
  s.B = Eigen::MatrixXd::Zero(2 * n, na);
  s.B.bottomRows(n) = Minv * m.Bu;
  s.E = Eigen::MatrixXd::Zero(2 * n, 2 * nc);
  s.E.bottomLeftCorner(n, nc) = Minv * m.Kw;
  s.E.bottomRightCorner(n, nc) = Minv * m.Cw;
  return s;
}

std::vector<Mode> modes(const MechanicalModel& m) {
  const StateSpaceModel s = state_space(m);
  const std::size_t n = m.size();
  Eigen::EigenSolver<Eigen::MatrixXd> es(s.A);
  if (es.info() != Eigen::Success) throw std::runtime_error("modes: the eigen solver failed");
  const double two_pi = 2 * std::numbers::pi;
  double largest = 0;
  for (Eigen::Index k = 0; k < s.A.rows(); ++k)
    largest = std::max(largest, std::abs(es.eigenvalues()[k]));
  // each eigenvector's shares of the dofs (summing to 1)
  const auto shares_of = [&](Eigen::Index k) {
    std::vector<double> share(n);
    Eigen::VectorXcd v = es.eigenvectors().col(k).head(static_cast<Eigen::Index>(n));
    if (m.shape_coordinates.size() > 0) v = m.shape_coordinates.cast<std::complex<double>>() * v;
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      share[i] = std::abs(v(static_cast<Eigen::Index>(i))) *
                 (i < m.shape_scale_m.size() ? m.shape_scale_m[i] : 1.0);
      total += share[i];
    }
    for (double& x : share)
      x = total > 0 ? x / total : 0.0;
    return share;
  };
  // one mode of eigenvalues l1, l2 (a complex pair, or two reals): s^2 + 2 zeta wn s + wn^2
  const auto mode_of = [&](std::complex<double> l1, std::complex<double> l2,
                           const std::vector<double>& share) {
    Mode md;
    const double product = std::real(l1 * l2), sum = std::real(l1 + l2);
    const double wn = std::sqrt(std::max(0.0, product));
    const bool rigid = !(wn > 1e-9 * std::max(1.0, largest));
    md.frequency_hz = rigid ? 0.0 : wn / two_pi;
    md.damped_frequency_hz = std::fabs(l1.imag()) / two_pi;
    md.damping_ratio = rigid ? std::numeric_limits<double>::quiet_NaN() : -sum / (2 * wn);
    for (std::size_t i = 0; i < n; ++i)
      md.participation.emplace_back(m.dofs[i], share[i]);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return share[a] > share[b]; });
    const auto label = [&](std::size_t i) { return i < m.labels.size() ? m.labels[i] : m.dofs[i]; };
    md.shape = (rigid ? "rigid " : "") + label(order[0]);
    if (n > 1 && share[order[1]] >= 0.5 * share[order[0]]) md.shape += " + " + label(order[1]);
    return md;
  };
  std::vector<Mode> out;
  std::vector<Eigen::Index> reals;
  for (Eigen::Index k = 0; k < s.A.rows(); ++k) {
    const std::complex<double> lambda = es.eigenvalues()[k];
    const double tol = 1e-9 * std::max(1.0, std::abs(lambda));
    if (lambda.imag() > tol)  // one mode per complex pair (the member with Im > 0)
      out.push_back(mode_of(lambda, std::conj(lambda), shares_of(k)));
    else if (lambda.imag() >= -tol)
      reals.push_back(k);
  }
  // real eigenvalues in pairs of the most alike shapes (an overdamped or a rigid motion has two)
  std::vector<std::vector<double>> real_share;
  for (const Eigen::Index k : reals)
    real_share.push_back(shares_of(k));
  std::vector<bool> used(reals.size(), false);
  for (std::size_t a = 0; a < reals.size(); ++a) {
    if (used[a]) continue;
    used[a] = true;
    std::size_t best = reals.size();
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t b = a + 1; b < reals.size(); ++b) {
      if (used[b]) continue;
      double d = 0;
      for (std::size_t i = 0; i < n; ++i)
        d += std::fabs(real_share[a][i] - real_share[b][i]);
      if (d < best_distance) best_distance = d, best = b;
    }
    const std::complex<double> la = es.eigenvalues()[reals[a]].real();
    if (best == reals.size()) {  // an odd one out: a first-order motion alone, s - lambda
      out.push_back(mode_of(la, la, real_share[a]));
      continue;
    }
    used[best] = true;
    std::vector<double> share(n);
    for (std::size_t i = 0; i < n; ++i)
      share[i] = (real_share[a][i] + real_share[best][i]) / 2;
    out.push_back(mode_of(la, es.eigenvalues()[reals[best]].real(), share));
  }
  std::sort(out.begin(), out.end(),
            [](const Mode& a, const Mode& b) { return a.frequency_hz < b.frequency_hz; });
  return out;
}

double fastest_rate_rad_s(const MechanicalModel& m) {
  const StateSpaceModel ss = state_space(m);
  const Eigen::VectorXcd ev = ss.A.eigenvalues();
  double fastest = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    fastest = std::max(fastest, std::abs(ev(i)));
  return fastest;
}

double slowest_decay_per_s(const MechanicalModel& m) {
  const StateSpaceModel ss = state_space(m);
  const Eigen::VectorXcd ev = ss.A.eigenvalues();
  double slowest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev(i).real() < 0) slowest = std::min(slowest, -ev(i).real());
  return std::isfinite(slowest) ? slowest : 0.0;
}

}  // namespace ridelab::model
