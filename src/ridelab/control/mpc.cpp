#include "ridelab/control/mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/linalg/sampled.hpp"

namespace ridelab::control {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void MpcSpec::validate() const {
  design.validate();
  if (horizon < 1 || horizon > 200)
    throw FieldError("horizon", "must be a whole number of periods from 1 to 200, got " +
                                    std::to_string(horizon));
}

std::shared_ptr<const MpcLaw> design_mpc(const model::MechanicalPlant& plant, const MpcSpec& spec,
                                         const MpcLimits& limits, double rate_hz,
                                         double intensity) {
  spec.validate();
  auto law = std::make_shared<MpcLaw>();
  law->lqr = design_lqr(plant, spec.design, rate_hz, intensity);
  law->limits = limits;
  const h2::DesignModel& d = law->lqr->design;
  const Index n = d.A.rows(), m = d.B.cols(), N = ix(spec.horizon);
  law->horizon = spec.horizon;
  law->actuators = static_cast<std::size_t>(m);
  law->period_s = 1 / rate_hz;
  const double T = law->period_s;
  const auto [phi, gamma] = linalg::zero_order_hold(d.A, d.B, T);
  // the states [x0; x1; ...; xN] = Sx x0 + Su U, U = [u0; ...; u(N-1)]
  law->Sx = MatrixXd::Zero((N + 1) * n, n);
  law->Su = MatrixXd::Zero((N + 1) * n, N * m);
  law->Sx.topRows(n).setIdentity();
  for (Index k = 1; k <= N; ++k) {
    law->Sx.middleRows(k * n, n) = phi * law->Sx.middleRows((k - 1) * n, n);
    law->Su.middleRows(k * n, n) = phi * law->Su.middleRows((k - 1) * n, n);
    law->Su.block(k * n, (k - 1) * m, n, m) = gamma;
  }
  // the cost: T (x'Qx + 2 x'Nu + u'Ru) per period, the continuous LQR's x'Xx at the end
  const h2::LqrCost c = h2::lqr_cost(d, spec.design.weights);
  const MatrixXd X = h2::lqr_solution(d, spec.design.weights).X;
  MatrixXd Qbar = MatrixXd::Zero((N + 1) * n, (N + 1) * n);
  MatrixXd Nbar = MatrixXd::Zero((N + 1) * n, N * m);
  MatrixXd Rbar = MatrixXd::Zero(N * m, N * m);
  for (Index k = 0; k < N; ++k) {
    Qbar.block(k * n, k * n, n, n) = T * c.Q;
    Nbar.block(k * n, k * m, n, m) = T * c.N;
    Rbar.block(k * m, k * m, m, m) = T * c.R;
  }
  Qbar.block(N * n, N * n, n, n) = X;
  const MatrixXd& Su = law->Su;
  const MatrixXd Hf =
      2 * (Su.transpose() * Qbar * Su + Su.transpose() * Nbar + Nbar.transpose() * Su + Rbar);
  const MatrixXd Gf = 2 * (Su.transpose() * Qbar + Nbar.transpose()) * law->Sx;
  // the forces delivered through the lag: f_k = (1 - a) f_k-1 + a u_k (a = 1 without one)
  const double a = limits.time_constant_s > 0 ? 1 - std::exp(-T / limits.time_constant_s) : 1.0;
  law->Lf = MatrixXd::Zero(N * m, m);
  law->Mf = MatrixXd::Zero(N * m, N * m);
  for (Index k = 0; k < N; ++k) {
    law->Lf.block(k * m, 0, m, m) =
        std::pow(1 - a, static_cast<double>(k + 1)) * MatrixXd::Identity(m, m);
    for (Index j = 0; j <= k; ++j)
      law->Mf.block(k * m, j * m, m, m) =
          a * std::pow(1 - a, static_cast<double>(k - j)) * MatrixXd::Identity(m, m);
  }
  const MatrixXd& Mf = law->Mf;
  MatrixXd H = Mf.transpose() * Hf * Mf;
  H = (H + H.transpose()) / 2;
  MatrixXd Fs = Mf.transpose() * Gf, Ff = Mf.transpose() * Hf * law->Lf;
  // the demands in units of force_scale_N, the cost scaled to a unit mean diagonal
  law->force_scale_N = std::isfinite(limits.max_force_N) ? limits.max_force_N : 1000.0;
  const double s = law->force_scale_N;
  H *= s * s;
  Fs *= s;
  Ff *= s * s;  // of the scaled f_prev
  law->cost_scale = H.diagonal().mean();
  H /= law->cost_scale;
  law->Fs = Fs / law->cost_scale;
  law->Ff = Ff / law->cost_scale;
  // each actuator's relative velocity over the design states (the semi-active bounds)
  law->velocity = MatrixXd::Zero(m, n);
  for (Index i = 0; i < m; ++i) {
    const model::Corner& corner = plant.corners()[static_cast<std::size_t>(i)];
    law->velocity.row(i) = h2::signal_output(plant, d, corner.velocity).c;
    law->velocity_signals.push_back(corner.velocity);
  }
  law->force_rows = std::isfinite(limits.max_force_N) || limits.semi_active();
  law->rate_rows = std::isfinite(limits.rate_limit_N_per_s);
  const Index rows = (law->force_rows ? N * m : 0) + (law->rate_rows ? N * m : 0);
  MatrixXd A = MatrixXd::Zero(std::max<Index>(rows, 1), N * m);
  Index r = 0;
  if (law->force_rows) {  // the delivered forces F = Lf f_prev + Mf U
    A.block(0, 0, N * m, N * m) = Mf;
    r += N * m;
  }
  if (law->rate_rows) {
    // f_k - f_k-1 (f_-1, the force held now, on the bounds' side)
    MatrixXd D = MatrixXd::Identity(N * m, N * m);
    for (Index k = 1; k < N; ++k)
      D.block(k * m, (k - 1) * m, m, m) = -MatrixXd::Identity(m, m);
    A.block(r, 0, N * m, N * m) = D * Mf;
    r += N * m;
  }
  // a force to 1e-5 of its scale is well below what any actuator resolves
  AdmmQp::Settings qs;
  qs.eps_abs = qs.eps_rel = 1e-5;
  qs.max_iterations = 1000;
  law->qp = std::make_shared<const AdmmQp>(H, A, qs);
  return law;
}

Mpc::Mpc(std::shared_ptr<const MpcLaw> law, std::size_t actuator)
    : law_(std::move(law)), actuator_(actuator), states_(law_->lqr) {
  if (actuator_ >= law_->actuators) throw std::invalid_argument("Mpc: no such actuator");
  reset();
}

void Mpc::reset() {
  states_.reset();
  v_ = VectorXd::Zero(law_->qp->variables());
  y_ = VectorXd::Zero(law_->qp->constraints());
  u_prev_ = VectorXd::Zero(ix(law_->actuators));
  warm_ = false;
  unconverged_ = 0;
}

double Mpc::force_N(const Measurement& m, double dt) {
  const MpcLaw& law = *law_;
  const VectorXd& x0 = states_.read(m, dt);
  const Index M = ix(law.actuators), N = ix(law.horizon), nv = N * M;
  const double s = law.force_scale_N;
  // the forces held over the period that ended: the lag's state
  for (Index i = 0; i < M; ++i)
    u_prev_[i] = m.signals[law.lqr->force_signals[static_cast<std::size_t>(i)]];
  const VectorXd f_prev = u_prev_ / s;
  const VectorXd q = law.Fs * x0 + law.Ff * f_prev;
  // warm start: the previous solution one period on
  VectorXd v0 = VectorXd::Zero(nv);
  if (warm_) {
    v0.head(nv - M) = v_.tail(nv - M);
    v0.tail(M) = v_.tail(M);
  }
  const Index rows = law.qp->constraints();
  VectorXd lo = VectorXd::Constant(rows, -kInf), hi = VectorXd::Constant(rows, kInf);
  const VectorXd shift = law.Lf * f_prev;  // the delivered forces' part from f_prev
  Index r = 0;
  if (law.force_rows) {
    // the states the previous solution predicts, for the damper's velocity in each period
    const VectorXd xs = law.Sx * x0 + law.Su * (s * (shift + law.Mf * v0));
    const Index n = ix(law.lqr->design.A.rows());
    for (Index k = 0; k < N; ++k)
      for (Index i = 0; i < M; ++i) {
        double a = -law.limits.max_force_N, b = law.limits.max_force_N;
        if (law.limits.semi_active()) {
          // u = -c v, c in [c_min, c_max]; the first period at the measured velocity
          const double v = k == 0 ? m.signals[law.velocity_signals[static_cast<std::size_t>(i)]]
                                  : law.velocity.row(i).dot(xs.segment(k * n, n));
          const double f1 = -law.limits.damping_min_N_s_per_m * v,
                       f2 = -law.limits.damping_max_N_s_per_m * v;
          a = std::max(a, std::min(f1, f2));
          b = std::min(b, std::max(f1, f2));
        }
        const Index row = r + k * M + i;
        lo[row] = a / s - shift[k * M + i];
        hi[row] = b / s - shift[k * M + i];
      }
    r += N * M;
  }
  if (law.rate_rows) {
    // D F = D Lf f_prev + D Mf U, with f_-1 = f_prev on the first row
    const double step = law.limits.rate_limit_N_per_s * law.period_s / s;
    for (Index k = 0; k < N; ++k)
      for (Index i = 0; i < M; ++i) {
        const double before = k == 0 ? f_prev[i] : shift[(k - 1) * M + i];
        const double offset = before - shift[k * M + i];
        lo[r + k * M + i] = offset - step;
        hi[r + k * M + i] = offset + step;
      }
  }
  // the multipliers one period on too, block by block (the force rows, then the rate rows)
  VectorXd y0 = VectorXd::Zero(rows);
  if (warm_)
    for (Index b = 0; b + nv <= rows; b += nv) {
      y0.segment(b, nv - M) = y_.segment(b + M, nv - M);
      y0.segment(b + nv - M, M) = y_.segment(b + nv - M, M);
    }
  AdmmQp::Result res = law.qp->solve(q, lo, hi, warm_ ? &v0 : nullptr, warm_ ? &y0 : nullptr);
  if (!res.converged) ++unconverged_;
  v_ = res.x;
  y_ = res.y;
  warm_ = true;
  // the first demand, such that the force it delivers is within its bounds whatever the iterate
  double u = s * v_[ix(actuator_)];
  if (law.force_rows) {
    const double a = law.Mf(ix(actuator_), ix(actuator_));  // the lag's gain on the demand
    u = std::clamp(u, s * lo[ix(actuator_)] / a, s * hi[ix(actuator_)] / a);
  }
  return u;
}

}  // namespace ridelab::control
