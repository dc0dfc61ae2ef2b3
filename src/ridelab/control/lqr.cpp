#include "ridelab/control/lqr.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/linalg/sampled.hpp"

namespace ridelab::control {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

std::size_t find_signal(const model::Plant& plant, const std::string& name) {
  const std::size_t i = plant.signal_index(name);
  if (i >= plant.signals().size()) throw std::invalid_argument("the plant has no signal " + name);
  return i;
}

}  // namespace

void LqrSpec::validate() const {
  weights.validate();
  if (!(deflection_noise_m > 0) || !std::isfinite(deflection_noise_m))
    throw FieldError("deflection_noise_m",
                     "must be a positive number (the sensor's RMS noise "
                     "at the controller rate), got " +
                         shown_number(deflection_noise_m));
  if (!(acceleration_noise_m_s2 > 0) || !std::isfinite(acceleration_noise_m_s2))
    throw FieldError("acceleration_noise_m_s2",
                     "must be a positive number (the sensor's RMS noise at the controller "
                     "rate), got " +
                         shown_number(acceleration_noise_m_s2));
}

std::shared_ptr<const LqrLaw> design_lqr(const model::MechanicalPlant& plant, const LqrSpec& spec,
                                         double rate_hz, double intensity) {
  spec.validate();
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("the controller rate must be a positive number");
  auto law = std::make_shared<LqrLaw>();
  h2::DesignOptions o;
  o.wk_states = spec.weights.wk;
  law->design = h2::design_model(plant, o);
  const h2::DesignModel& d = law->design;
  law->K = h2::lqr_gain(d, spec.weights);
  law->period_s = 1 / rate_hz;
  law->estimated = spec.estimated;
  const double T = law->period_s;
  const Index ns = d.A.rows(), m = d.B.cols();

  // each contact's road height signal (the plant names it after the contact)
  for (const auto& contact : plant.contacts())
    law->road_signals.push_back(
        find_signal(plant, contact.name.empty() ? "road_m" : contact.name + "_road_m"));
  law->comfort_signal = find_signal(plant, d.comfort_signal);
  for (const model::Corner& c : plant.corners())
    law->force_signals.push_back(c.force);

  const auto [phi, gamma] = linalg::zero_order_hold(d.A, d.B, T);
  if (!spec.estimated) {
    if (d.wk_states) {
      const h2::StateSpace wk = h2::wk_filter();
      linalg::Held f = linalg::zero_order_hold(wk.A, wk.B, T);
      law->phi_f = std::move(f.phi);
      law->gamma_f = std::move(f.gamma);
    }
    law->sampled_spectral_radius = linalg::spectral_radius(phi - gamma * law->K);
  } else {
    // y = C s + D u + H nu + v: each corner's deflection, the comfort acceleration, optionally
    // each wheel's acceleration (with the tyre damping's direct road-velocity term H)
    std::vector<h2::Output> rows;
    std::vector<double> noise;
    for (const model::Corner& c : plant.corners()) {
      rows.push_back(h2::signal_output(plant, d, c.deflection));
      law->measured_signals.push_back(c.deflection);
      noise.push_back(spec.deflection_noise_m);
    }
    rows.push_back(d.comfort);
    law->measured_signals.push_back(law->comfort_signal);
    noise.push_back(spec.acceleration_noise_m_s2);
    if (spec.measure_wheel_acceleration)
      for (const model::Corner& c : plant.corners()) {
        rows.push_back(h2::signal_output(plant, d, c.wheel_acceleration));
        law->measured_signals.push_back(c.wheel_acceleration);
        noise.push_back(spec.acceleration_noise_m_s2);
      }
    const Index p = ix(rows.size()), nc = ix(d.contacts);
    MatrixXd C(p, ns), D(p, m), H = MatrixXd::Zero(p, nc);
    for (Index i = 0; i < p; ++i) {
      C.row(i) = rows[static_cast<std::size_t>(i)].c;
      D.row(i) = rows[static_cast<std::size_t>(i)].d;
      if (rows[static_cast<std::size_t>(i)].e.size() == nc)
        H.row(i) = rows[static_cast<std::size_t>(i)].e;
    }
    // a sensor's RMS sigma at the sample rate is white noise of intensity sigma^2 T
    MatrixXd Rv = MatrixXd::Zero(p, p);
    for (Index i = 0; i < p; ++i)
      Rv(i, i) = noise[static_cast<std::size_t>(i)] * noise[static_cast<std::size_t>(i)] * T;
    const MatrixXd Qn = intensity * MatrixXd::Identity(nc, nc);
    const MatrixXd Rn = H * Qn * H.transpose() + Rv, Nn = Qn * H.transpose();
    law->L = linalg::kalman(d.A, d.G, C, Qn, Rn, Nn).L;
    // s^' = (A - L C) s^ + B u + L z, z = y - D u (the state part of the measurement), z held
    MatrixXd inputs(ns, m + p);
    inputs << d.B, law->L;
    const auto [phi_e, gamma_e] = linalg::zero_order_hold(d.A - law->L * C, inputs, T);
    law->phi_e = phi_e;
    law->gamma_u = gamma_e.leftCols(m);
    law->gamma_y = gamma_e.rightCols(p);
    law->measurement_D = D;
    // the sampled loop: s+ = Phi s - Gamma K s^,  s^+ = Gz C s + (Phi_e - Gu K) s^
    MatrixXd loop(2 * ns, 2 * ns);
    loop << phi, -gamma * law->K, law->gamma_y * C, law->phi_e - law->gamma_u * law->K;
    law->sampled_spectral_radius = linalg::spectral_radius(loop);
  }
  if (!(law->sampled_spectral_radius < 1))
    throw FieldError("r_force", "the design is too fast for the controller rate (" +
                                    shown_number(rate_hz) +
                                    " Hz): its sampled closed loop is unstable (spectral radius " +
                                    shown_number(law->sampled_spectral_radius) +
                                    "); raise r_force or controller_rate_hz");
  return law;
}

DesignStates::DesignStates(std::shared_ptr<const LqrLaw> law) : law_(std::move(law)) {
  reset();
}

void DesignStates::reset() {
  const h2::DesignModel& d = law_->design;
  s_ = Eigen::VectorXd::Zero(d.A.rows());
  xf_ = Eigen::VectorXd::Zero(ix(d.wk_states));
  y_ = Eigen::VectorXd::Zero(ix(law_->measured_signals.size()));
  xw_ = Eigen::VectorXd::Zero(ix(d.plant_states + d.contacts));
  a_state_ = 0;
  first_ = true;
}

const Eigen::VectorXd& DesignStates::read(const Measurement& m, double dt) {
  const LqrLaw& law = *law_;
  const h2::DesignModel& d = law.design;
  if (m.signals.empty() || m.state.size() != d.plant_states)
    throw std::logic_error(
        "DesignStates: the simulator did not pass the plant's state and signals");
  if (std::fabs(dt - law.period_s) > 1e-9 * law.period_s)
    throw std::logic_error("DesignStates: designed for another controller period");
  // the forces applied over the period that just ended (held since the previous sample)
  Eigen::VectorXd u_prev(d.B.cols());
  for (std::size_t i = 0; i < law.force_signals.size(); ++i)
    u_prev[ix(i)] = m.signals[law.force_signals[i]];
  if (law.estimated) {
    // one step of the Kalman filter over the period that ended, with the force applied then;
    // the law reads s^ before this sample's measurement enters it
    if (!first_) s_ = law.phi_e * s_ + law.gamma_u * u_prev + law.gamma_y * y_;
    for (std::size_t i = 0; i < law.measured_signals.size(); ++i)
      y_[ix(i)] = m.signals[law.measured_signals[i]];
    y_ -= law.measurement_D * u_prev;  // z = y - D u: the force the sensors saw is known
    first_ = false;
    return s_;
  }
  // full state: s = [to_design [x; w]; xf]
  if (d.wk_states && !first_) {
    // the comfort acceleration over the period that ended: its state part at its start
    // (a_seen - d u_before) plus the forces applied over it
    xf_ = law.phi_f * xf_ + law.gamma_f * (a_state_ + d.comfort.d.dot(u_prev));
  }
  for (std::size_t i = 0; i < d.plant_states; ++i)
    xw_[ix(i)] = m.state[i];
  for (std::size_t j = 0; j < d.contacts; ++j)
    xw_[ix(d.plant_states + j)] = m.signals[law.road_signals[j]];
  s_.head(ix(d.plant_states + d.road_states)) = d.to_design * xw_;
  s_.tail(ix(d.wk_states)) = xf_;
  if (d.wk_states) a_state_ = m.signals[law.comfort_signal] - d.comfort.d.dot(u_prev);
  first_ = false;
  return s_;
}

Lqr::Lqr(std::shared_ptr<const LqrLaw> law, std::size_t actuator)
    : states_(std::move(law)), actuator_(actuator) {
  const LqrLaw& l = states_.law();
  if (actuator_ >= static_cast<std::size_t>(l.K.rows()))
    throw std::invalid_argument("Lqr: no such actuator");
  for (Index j = 0; j < l.K.cols(); ++j)
    gain_.push_back(-l.K(ix(actuator_), j));
}

void Lqr::reset() {
  states_.reset();
}

double Lqr::force_N(const Measurement& m, double dt) {
  const Eigen::VectorXd& s = states_.read(m, dt);
  // from +0 in the states' order, as a Sugeno consequent sums (never -0: a sum from +0 is not)
  double u = 0.0;
  for (std::size_t j = 0; j < gain_.size(); ++j)
    u += gain_[j] * s[ix(j)];
  return u;
}

fuzzy::FisSpec lqr_fis(const LqrLaw& law, std::size_t actuator, const std::string& name,
                       const std::vector<double>& state_rms, double force_rms,
                       double range_sigmas) {
  const h2::DesignModel& d = law.design;
  const std::size_t n = d.states.size();
  if (actuator >= static_cast<std::size_t>(law.K.rows()))
    throw std::invalid_argument("lqr_fis: no such actuator");
  if (state_rms.size() != n)
    throw std::invalid_argument("lqr_fis: one RMS per design state is needed");
  if (!(range_sigmas > 0) || !std::isfinite(range_sigmas))
    throw std::invalid_argument("lqr_fis: the range must be a positive number of RMS values");
  fuzzy::FisSpec f;
  f.name = name;
  f.type = fuzzy::FisType::sugeno;
  f.and_method = fuzzy::Op::prod;
  f.or_method = fuzzy::Op::probor;
  f.implication = fuzzy::Op::prod;
  f.aggregation = fuzzy::Op::sum;
  f.defuzz = fuzzy::Defuzz::wtaver;
  const auto half_range = [&](double rms) {
    return rms > 0 && std::isfinite(rms) ? range_sigmas * rms : 1.0;
  };
  fuzzy::Rule rule;
  for (std::size_t j = 0; j < n; ++j) {
    const double r = half_range(state_rms[j]);
    // 1 over a thousand ranges each side: the state is never outside it on a car
    f.inputs.push_back(
        {d.states[j],
         -r,
         r,
         {{"all", fuzzy::Shape::trapmf, {-2000 * r, -1000 * r, 1000 * r, 2000 * r}}}});
    rule.antecedents.push_back({0, false, 0});
  }
  std::vector<double> k;
  for (std::size_t j = 0; j < n; ++j)
    k.push_back(-law.K(ix(actuator), ix(j)));
  k.push_back(0.0);
  const double ru = half_range(force_rms);
  f.outputs.push_back({"u", -ru, ru, {{"law", fuzzy::Shape::linear, k}}});
  rule.consequents.push_back({0, false, 0});
  f.rules.push_back(rule);
  return f;
}

std::optional<LinearLaw> Lqr::linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                         double dt) const {
  const LqrLaw& law = states_.law();
  const h2::DesignModel& d = law.design;
  if (corner != actuator_ || std::fabs(dt - law.period_s) > 1e-9 * law.period_s)
    throw std::logic_error("Lqr::linear_law: another corner or controller period");
  const Index nx = ix(d.plant_states), nc = ix(d.contacts), m = d.B.cols(), nw = ix(d.road_states),
              nf = ix(d.wk_states), w = ix(law_input_width(plant));
  const Eigen::RowVectorXd k = law.K.row(ix(actuator_));
  LinearLaw l;
  if (law.estimated) {
    // xi = [s^ before its update; z of the previous sample]; y = [measured; forces held]
    const Index p = ix(law.measured_signals.size()), ns = d.A.rows();
    l.Y = MatrixXd(p + m, w);
    for (Index i = 0; i < p; ++i)
      l.Y.row(i) = signal_row(plant, law.measured_signals[static_cast<std::size_t>(i)]);
    for (Index i = 0; i < m; ++i)
      l.Y.row(p + i) = signal_row(plant, law.force_signals[static_cast<std::size_t>(i)]);
    l.A = MatrixXd::Zero(ns + p, ns + p);
    l.A.topLeftCorner(ns, ns) = law.phi_e;
    l.A.topRightCorner(ns, p) = law.gamma_y;
    l.B = MatrixXd::Zero(ns + p, p + m);
    l.B.topRightCorner(ns, m) = law.gamma_u;
    l.B.bottomLeftCorner(p, p).setIdentity();
    l.B.bottomRightCorner(p, m) = -law.measurement_D;
    l.C = MatrixXd(1, ns + p);
    l.C << -k * law.phi_e, -k * law.gamma_y;
    l.D = MatrixXd::Zero(1, p + m);
    l.D.rightCols(m) = -k * law.gamma_u;
    return l;
  }
  // full state: u = -k [to_design [x; w]; xf]; y = [x; w; the comfort signal; forces held]
  const Eigen::RowVectorXd k_xw = k.head(nx + nw) * d.to_design;  // over [x; w]
  l.Y = MatrixXd(nx + nc + 1 + m, w);
  for (Index i = 0; i < nx; ++i)
    l.Y.row(i) = state_row(plant, static_cast<std::size_t>(i));
  for (Index j = 0; j < nc; ++j)
    l.Y.row(nx + j) = signal_row(plant, law.road_signals[static_cast<std::size_t>(j)]);
  l.Y.row(nx + nc) = signal_row(plant, law.comfort_signal);
  for (Index i = 0; i < m; ++i)
    l.Y.row(nx + nc + 1 + i) = signal_row(plant, law.force_signals[static_cast<std::size_t>(i)]);
  const Index p = l.Y.rows();
  l.D = MatrixXd::Zero(1, p);
  l.D.leftCols(nx + nc) = -k_xw;
  if (nf == 0) {
    l.A = MatrixXd::Zero(0, 0);
    l.B = MatrixXd::Zero(0, p);
    l.C = MatrixXd::Zero(1, 0);
    return l;
  }
  // xi = [xf before its update; the comfort acceleration's state part at the last sample]:
  // xf+ = Phi_f xf + Gamma_f (a_state + d u_held), a_state+ = a_seen - d u_held
  const Eigen::RowVectorXd kf = k.tail(nf), dc = d.comfort.d;
  l.A = MatrixXd::Zero(nf + 1, nf + 1);
  l.A.topLeftCorner(nf, nf) = law.phi_f;
  l.A.topRightCorner(nf, 1) = law.gamma_f;
  l.B = MatrixXd::Zero(nf + 1, p);
  l.B.topRightCorner(nf, m) = law.gamma_f * dc;
  l.B(nf, nx + nc) = 1;
  l.B.bottomRightCorner(1, m) = -dc;
  l.C = MatrixXd(1, nf + 1);
  l.C << -kf * law.phi_f, -kf * law.gamma_f;
  l.D.rightCols(m) = -kf * law.gamma_f * dc;
  return l;
}

}  // namespace ridelab::control
