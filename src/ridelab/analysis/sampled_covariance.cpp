#include "ridelab/analysis/sampled_covariance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "ridelab/linalg/riccati.hpp"
#include "ridelab/linalg/sampled.hpp"

namespace ridelab::analysis {
namespace {

namespace h2 = control::h2;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::RowVectorXd;

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

}  // namespace

std::optional<SampledLoop> sampled_rms(const model::MechanicalPlant& plant,
                                       const h2::DesignModel& d,
                                       std::span<const control::Controller* const> controllers,
                                       double T, double intensity, std::string& why) {
  const std::size_t m = plant.actuators().size(), nx = d.plant_states, nc = d.contacts;
  if (controllers.size() != m || static_cast<std::size_t>(d.B.cols()) != m)
    throw std::invalid_argument("sampled_rms: one controller per actuator");
  if (!(T > 0) || !(intensity > 0)) throw std::invalid_argument("sampled_rms: T and W > 0");
  const Index ns = d.A.rows(), zw = ix(control::law_input_width(plant));

  // the laws, side by side: xi = [xi_0; xi_1; ...], y = [y_0; y_1; ...]
  std::vector<control::LinearLaw> laws;
  Index nxi = 0, ny = 0;
  for (std::size_t i = 0; i < m; ++i) {
    auto l = controllers[i]->linear_law(plant, i, T);
    if (!l) {
      why = "not a linear law";
      return std::nullopt;
    }
    nxi += l->A.rows();
    ny += l->Y.rows();
    laws.push_back(std::move(*l));
  }
  MatrixXd Ac = MatrixXd::Zero(nxi, nxi), Bc = MatrixXd::Zero(nxi, ny),
           Cc = MatrixXd::Zero(ix(m), nxi), Dc = MatrixXd::Zero(ix(m), ny), Y(ny, zw);
  {
    Index a = 0, b = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const control::LinearLaw& l = laws[i];
      const Index na = l.A.rows(), nb = l.Y.rows();
      Ac.block(a, a, na, na) = l.A;
      Bc.block(a, b, na, nb) = l.B;
      Cc.block(ix(i), a, 1, na) = l.C;
      Dc.block(ix(i), b, 1, nb) = l.D;
      Y.middleRows(b, nb) = l.Y;
      a += na;
      b += nb;
    }
  }
  // y = Ys s + Yu u_held over the design state; what the laws use of it ([Bc; Dc] Y) must not
  // hold the road velocity (white noise sampled) or, in relative coordinates, an absolute height
  MatrixXd used(nxi + ix(m), ny);
  used << Bc, Dc;
  const MatrixXd UY = used * Y;
  const double scale = std::max(UY.cwiseAbs().maxCoeff(), 1e-300);
  const MatrixXd Yx = Y.leftCols(ix(nx)), Yu = Y.middleCols(ix(nx), ix(m)),
                 Yw = Y.middleCols(ix(nx + m), ix(nc)), Ywd = Y.rightCols(ix(nc));
  if ((used * Ywd).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    why =
        "it reads the road velocity directly (a wheel acceleration with tyre damping: sampled "
        "white noise)";
    return std::nullopt;
  }
  MatrixXd Ys = MatrixXd::Zero(ny, ns);
  Ys.leftCols(ix(nx)) = Yx;
  if (d.relative) {
    // x = s_plant + [S; 0] w: the height terms [Yx_q S + Yw] must vanish in what is used
    const MatrixXd S = -d.to_design.topRightCorner(ix(nx / 2), ix(nc));
    const MatrixXd hw = Yx.leftCols(ix(nx / 2)) * S + Yw;
    if ((used * hw).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      why = "it reads an absolute height";
      return std::nullopt;
    }
  } else {
    Ys.middleCols(ix(nx), ix(nc)) = Yw;  // the road heights are states
  }

  // the loop z = [s; xi; u_held]: u = Ku z
  const Index nz = ns + nxi + ix(m);
  MatrixXd Ku(ix(m), nz);
  Ku << Dc * Ys, Cc, Dc * Yu;
  const MatrixXd GWG = intensity * d.G * d.G.transpose();
  // sub-steps short against the fastest mode of the design model
  const double fastest = linalg::spectral_radius(d.A);
  std::size_t N = static_cast<std::size_t>(std::ceil(T * fastest / 0.05));
  N = std::max<std::size_t>(8, N + (N % 2));
  const double h = T / static_cast<double>(N);
  const linalg::Held one = linalg::zero_order_hold(d.A, d.B, h);
  const MatrixXd one_qd = linalg::held_noise_covariance(d.A, GWG, h);
  std::vector<MatrixXd> phi(N + 1), gamma(N + 1), qd(N + 1);
  phi[0] = MatrixXd::Identity(ns, ns);
  gamma[0] = MatrixXd::Zero(ns, ix(m));
  qd[0] = MatrixXd::Zero(ns, ns);
  for (std::size_t k = 0; k < N; ++k) {
    phi[k + 1] = one.phi * phi[k];
    gamma[k + 1] = gamma[k] + phi[k] * one.gamma;
    qd[k + 1] = one.phi * qd[k] * one.phi.transpose() + one_qd;
  }
  MatrixXd F = MatrixXd::Zero(nz, nz);
  F.topRows(ns).leftCols(ns) = phi[N];
  F.topRows(ns) += gamma[N] * Ku;
  F.block(ns, 0, nxi, ns) = Bc * Ys;
  F.block(ns, ns, nxi, nxi) = Ac;
  F.block(ns, ns + nxi, nxi, ix(m)) = Bc * Yu;
  F.bottomRows(ix(m)) = Ku;
  SampledLoop out;
  out.spectral_radius = linalg::spectral_radius(F);
  out.substeps = N;
  if (!(out.spectral_radius < 1)) {
    why = "its sampled loop is unstable (spectral radius " + std::to_string(out.spectral_radius) +
          ")";
    return std::nullopt;
  }
  MatrixXd Qz = MatrixXd::Zero(nz, nz);
  Qz.topLeftCorner(ns, ns) = qd[N];
  MatrixXd P;
  try {
    P = linalg::discrete_lyapunov(F, Qz);
  } catch (const linalg::SolveError& e) {
    why = e.what();
    return std::nullopt;
  }
  // the mean variance over the period of c s(t) + dd u, Simpson's rule
  const auto rms_of = [&](const h2::Output& o) {
    double sum = 0;
    for (std::size_t k = 0; k <= N; ++k) {
      RowVectorXd L = (o.c * gamma[k] + o.d) * Ku;
      L.head(ns) += o.c * phi[k];
      const double v = L.dot(P * L.transpose()) + o.c.dot(qd[k] * o.c.transpose());
      const double w = (k == 0 || k == N) ? 1 : (k % 2 ? 4 : 2);
      sum += w * v;
    }
    return std::sqrt(std::max(0.0, sum / (3.0 * static_cast<double>(N))));
  };
  h2::Rms& r = out.rms;
  r.accel_m_s2 = rms_of(d.comfort);
  r.aw_m_s2 = d.wk_states ? rms_of(d.comfort_wk) : std::nan("");
  for (const h2::Output& t : d.travel)
    r.travel_m.push_back(rms_of(t));
  for (std::size_t j = 0; j < d.tyre_spring.size(); ++j)
    r.tyre_load_fraction.push_back(rms_of(d.tyre_spring[j]) / d.static_load_N[j]);
  for (const h2::Output& f : d.force)
    r.force_N.push_back(rms_of(f));
  return out;
}

}  // namespace ridelab::analysis
