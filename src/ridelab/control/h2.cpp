#include "ridelab/control/h2.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/model/iso2631_wk.hpp"
#include "ridelab/model/mechanical.hpp"

namespace ridelab::control::h2 {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::RowVectorXd;

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

// One section (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0) in controllable canonical form.
StateSpace section(const model::WkSection& w) {
  const double b2 = w.n2 / w.d2, b1 = w.n1 / w.d2, b0 = w.n0 / w.d2;
  const double a1 = w.d1 / w.d2, a0 = w.d0 / w.d2;
  StateSpace s;
  s.A = MatrixXd{{0, 1}, {-a0, -a1}};
  s.B = MatrixXd{{0}, {1}};
  s.C = MatrixXd{{b0 - b2 * a0, b1 - b2 * a1}};
  s.D = MatrixXd{{b2}};
  return s;
}

// second after first: u -> first -> second -> y
StateSpace series(const StateSpace& first, const StateSpace& second) {
  const Index n1 = first.A.rows(), n2 = second.A.rows();
  StateSpace s;
  s.A = MatrixXd::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n1, n1) = first.A;
  s.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  s.A.bottomRightCorner(n2, n2) = second.A;
  s.B = MatrixXd(n1 + n2, first.B.cols());
  s.B << first.B, second.B * first.D;
  s.C = MatrixXd(second.C.rows(), n1 + n2);
  s.C << second.D * first.C, second.C;
  s.D = second.D * first.D;
  return s;
}

// The rows of a design model's output: c over s, d over u.
Output make_output(std::string name, std::size_t states, std::size_t actuators) {
  return {std::move(name), RowVectorXd::Zero(ix(states)), RowVectorXd::Zero(ix(actuators)), {}};
}

// z = [x; u; w; w'; delta]; with a leak w' = -eps w + nu, in relative coordinates x = [r; q']
// + [S; 0] w (the row's height terms must then cancel: a relative signal)
Output detail_signal_row(const model::MechanicalPlant& plant, const DesignModel& d, std::size_t ns,
                         std::size_t signal, bool keep_rates) {
  const std::size_t nx = d.plant_states, n = nx / 2, c = d.contacts,
                    m = static_cast<std::size_t>(d.B.cols());
  const auto row = plant.output_row(signal);
  const std::string& name = plant.signals().at(signal).name;
  if (row.size() < nx + m + 2 * c)
    throw std::invalid_argument("signal " + name + " is not a linear signal of the plant");
  Output out = make_output(name, ns, m);
  for (std::size_t k = 0; k < nx; ++k)
    if (keep_rates || k < n) out.c[ix(k)] = row[k];
  for (std::size_t k = 0; k < m; ++k)
    out.d[ix(k)] = row[nx + k];
  out.e = RowVectorXd::Zero(ix(c));
  for (std::size_t j = 0; j < c; ++j) {
    const double wd = keep_rates ? row[nx + m + c + j] : 0.0;
    out.e[ix(j)] = wd;
    if (d.relative) {
      // the height terms: those of the positions through S (to_design's -S block) and its own
      double h = row[nx + m + j], scale = std::abs(h);
      for (std::size_t k = 0; k < n; ++k) {
        h -= row[k] * d.to_design(ix(k), ix(nx + j));
        scale = std::max(scale, std::abs(row[k] * d.to_design(ix(k), ix(nx + j))));
      }
      if (std::abs(h) > 1e-9 * std::max(scale, 1e-300) && std::abs(h) > 0)
        throw std::invalid_argument("signal " + name +
                                    " is an absolute height, not a relative quantity: its "
                                    "variance on a road (a random walk in height) is unbounded");
    } else {
      out.c[ix(nx + j)] = row[nx + m + j] - d.road_leak_rad_s * wd;
    }
  }
  return out;
}

double rms_of(const Output& o, const MatrixXd& K, const MatrixXd& P) {
  const RowVectorXd c = K.size() ? RowVectorXd(o.c - o.d * K) : o.c;
  return std::sqrt(std::max(0.0, c.dot(P * c.transpose())));
}

double max_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, x);
  return m;
}

}  // namespace

StateSpace wk_filter() {
  const auto sections = model::wk_sections();
  StateSpace s = section(sections.front());
  for (std::size_t i = 1; i < sections.size(); ++i)
    s = series(s, section(sections[i]));
  return s;
}

DesignModel design_model(const model::MechanicalPlant& plant, const DesignOptions& o) {
  if (!plant.linear())
    throw std::invalid_argument(
        "the plant is not linear (unrestrained cargo): H2 design and covariances need a linear "
        "plant; tie the cargo down (vehicle.cargo.restrained = true)");
  if (!(o.road_leak_hz >= 0) || !std::isfinite(o.road_leak_hz))
    throw std::invalid_argument("road_leak_hz must be 0 (relative coordinates) or positive");
  const model::MechanicalModel& mm = *plant.linear();
  const model::StateSpaceModel ss = model::state_space(mm);
  const std::size_t n = mm.size(), nx = 2 * n, m = mm.actuators.size(), c = mm.contacts.size();
  const StateSpace wk = wk_filter();
  const std::size_t nf = o.wk_states ? static_cast<std::size_t>(wk.A.rows()) : 0;
  // several contacts as independent inputs: their height difference is a random walk too, and
  // a static one loads the tyres differently, so relative coordinates cannot remove it (the
  // wheelbase delay would); those plants keep leaky road heights at kMultiContactLeakHz
  const bool relative = o.road_leak_hz == 0 && c == 1;
  const double leak_hz = relative || o.road_leak_hz > 0 ? o.road_leak_hz : kMultiContactLeakHz;
  const std::size_t nw = relative ? 0 : c;
  const std::size_t ns = nx + nw + nf;

  DesignModel d;
  d.plant_states = nx;
  d.contacts = c;
  d.road_states = nw;
  d.wk_states = nf;
  d.relative = relative;
  d.states = plant.state_names();
  if (!relative)
    for (const auto& contact : plant.contacts())
      d.states.push_back(contact.name.empty() ? "road_m" : contact.name + "_road_m");
  for (std::size_t i = 0; i < nf; ++i)
    d.states.push_back("wk_" + std::to_string(i + 1));

  // x' = A x + B u + Eh w + Er w'
  const MatrixXd Eh = ss.E.leftCols(ix(c)), Er = ss.E.rightCols(ix(c));
  d.A = MatrixXd::Zero(ix(ns), ix(ns));
  d.B = MatrixXd::Zero(ix(ns), ix(m));
  d.G = MatrixXd::Zero(ix(ns), ix(c));
  d.A.topLeftCorner(ix(nx), ix(nx)) = ss.A;
  d.B.topRows(ix(nx)) = ss.B;
  d.to_design = MatrixXd::Identity(ix(nx + nw), ix(nx + c));
  double eps = 0;
  if (relative) {
    // S: the static positions per unit road height, from the rate rows of A q + Eh w = 0 (the
    // position rows of A are [0 I] and Eh's are zero); x = [r; q'] + [S; 0] w turns
    // A x + Eh w into A [r; q'] and w' = nu into -[S; 0] nu
    const MatrixXd S = -ss.A.bottomLeftCorner(ix(n), ix(n)).fullPivLu().solve(Eh.bottomRows(ix(n)));
    d.to_design.topRightCorner(ix(n), ix(c)) = -S;
    d.G.topRows(ix(nx)) = Er;
    d.G.topRows(ix(n)) -= S;
  } else {
    // w' = -eps w + nu
    eps = 2 * std::numbers::pi * leak_hz;
    d.A.block(0, ix(nx), ix(nx), ix(c)) = Eh - eps * Er;
    d.A.block(ix(nx), ix(nx), ix(c), ix(c)) = -eps * MatrixXd::Identity(ix(c), ix(c));
    d.G.topRows(ix(nx)) = Er;
    d.G.block(ix(nx), 0, ix(c), ix(c)).setIdentity();
  }

  d.road_leak_rad_s = eps;
  // A plant signal as a row over s and u; `keep_rates` false drops the q' and w' terms (the tyre
  // spring force).
  const auto signal_row = [&](std::size_t signal, const std::string& name, bool keep_rates,
                              bool allow_direct) {
    Output out = detail_signal_row(plant, d, ns, signal, keep_rates);
    out.name = name;
    if (!allow_direct && !out.e.isZero())
      throw std::invalid_argument("signal " + plant.signals().at(signal).name +
                                  " has a direct road-velocity term (white noise: infinite "
                                  "variance); choose a body or floor acceleration");
    return out;
  };

  d.comfort_signal = o.comfort_signal.empty() ? plant.signals().at(plant.floor_acceleration()).name
                                              : o.comfort_signal;
  const std::size_t comfort_index = plant.signal_index(d.comfort_signal);
  if (comfort_index >= plant.signals().size())
    throw std::invalid_argument("the plant has no signal " + d.comfort_signal);
  d.comfort = signal_row(comfort_index, "comfort", true, false);

  for (const model::Corner& corner : plant.corners()) {
    d.travel.push_back(signal_row(corner.deflection, corner.prefix + "travel", true, false));
    d.force.push_back(signal_row(corner.force, corner.prefix + "force", true, false));
    d.tyre_spring.push_back(
        signal_row(corner.tyre_force, corner.prefix + "tyre_spring", false, true));
    d.static_load_N.push_back(corner.static_load_N);
    // k_t: the tyre force's coefficient on the road height under it
    const auto row = plant.output_row(corner.tyre_force);
    double kt = 0;
    for (std::size_t j = 0; j < c; ++j)
      kt = std::max(kt, std::abs(row[nx + m + j]));
    d.tyre_stiffness_N_per_m.push_back(kt);
  }
  if (d.tyre_spring.size() != c)
    throw std::invalid_argument("the plant's corners and contacts do not pair up");

  d.comfort_wk = make_output("comfort_wk", ns, m);
  if (nf) {
    const Index f0 = ix(nx + nw);
    // xf' = Af xf + Bf a,  a = c_a s + d_a u
    d.A.block(f0, 0, ix(nf), ix(ns)) += wk.B * d.comfort.c;
    d.A.block(f0, f0, ix(nf), ix(nf)) += wk.A;
    d.B.block(f0, 0, ix(nf), ix(m)) = wk.B * d.comfort.d;
    d.comfort_wk.c = wk.D(0, 0) * d.comfort.c;
    d.comfort_wk.c.segment(f0, ix(nf)) += wk.C.row(0);
    d.comfort_wk.d = wk.D(0, 0) * d.comfort.d;
  }
  return d;
}

Output signal_output(const model::MechanicalPlant& plant, const DesignModel& d,
                     std::size_t signal) {
  return detail_signal_row(plant, d, static_cast<std::size_t>(d.A.rows()), signal, true);
}

void Weights::validate() const {
  for (auto [v, name] : {std::pair{q_accel, "q_accel"}, {q_travel, "q_travel"}, {q_tyre, "q_tyre"}})
    if (!std::isfinite(v) || v < 0)
      throw FieldError(name, "must be a finite number >= 0, got " + shown_number(v));
  if (!(r_force > 0) || !std::isfinite(r_force))
    throw FieldError("r_force",
                     "must be a finite number > 0, got " + shown_number(r_force) +
                         ": an LQR needs a force penalty (R positive definite; with weighting = "
                         "\"wk\" a vanishing one is also degenerate, moving the acceleration to "
                         "frequencies Wk ignores with ever larger forces)");
  if (q_accel == 0 && q_travel == 0 && q_tyre == 0)
    throw FieldError("q_accel", "q_accel, q_travel and q_tyre are all 0: nothing to minimise");
}

LqrCost lqr_cost(const DesignModel& d, const Weights& w) {
  w.validate();
  if (w.wk && d.wk_states == 0)
    throw std::invalid_argument("weighting = \"wk\" needs a design model with the Wk states");
  const Index ns = d.A.rows(), m = d.B.cols();
  MatrixXd Q = MatrixXd::Zero(ns, ns), N = MatrixXd::Zero(ns, m), R = MatrixXd::Zero(m, m);
  const auto add = [&](const Output& o, double q) {
    if (q == 0) return;
    Q += q * o.c.transpose() * o.c;
    N += q * o.c.transpose() * o.d;
    R += q * o.d.transpose() * o.d;
  };
  add(w.wk ? d.comfort_wk : d.comfort, w.q_accel);
  for (const Output& t : d.travel)
    add(t, w.q_travel);
  for (std::size_t j = 0; j < d.tyre_spring.size(); ++j) {
    // tyre deflection = spring force / k_t
    const double kt = d.tyre_stiffness_N_per_m[j];
    if (kt != 0) add(d.tyre_spring[j], w.q_tyre / (kt * kt));
  }
  R += w.r_force * MatrixXd::Identity(m, m);
  return {Q, N, R};
}

linalg::CareSolution lqr_solution(const DesignModel& d, const Weights& w) {
  const LqrCost c = lqr_cost(d, w);
  return linalg::care(d.A, d.B, c.Q, c.R, c.N);
}

MatrixXd lqr_gain(const DesignModel& d, const Weights& w) {
  return lqr_solution(d, w).K;
}

Rms closed_loop_rms(const DesignModel& d, const MatrixXd& K, double intensity) {
  if (!(intensity > 0) || !std::isfinite(intensity))
    throw std::invalid_argument("the road velocity intensity must be a positive number");
  const MatrixXd Acl = K.size() ? MatrixXd(d.A - d.B * K) : d.A;
  const MatrixXd P = linalg::lyapunov(Acl, intensity * d.G * d.G.transpose());
  Rms r;
  r.accel_m_s2 = rms_of(d.comfort, K, P);
  r.aw_m_s2 = d.wk_states ? rms_of(d.comfort_wk, K, P) : std::nan("");
  for (const Output& t : d.travel)
    r.travel_m.push_back(rms_of(t, K, P));
  for (std::size_t j = 0; j < d.tyre_spring.size(); ++j)
    r.tyre_load_fraction.push_back(rms_of(d.tyre_spring[j], K, P) / d.static_load_N[j]);
  for (const Output& f : d.force)
    r.force_N.push_back(rms_of(f, K, P));
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    r.state.push_back(std::sqrt(std::max(P(i, i), 0.0)));
  return r;
}

double Rms::max_travel_m() const {
  return max_of(travel_m);
}
double Rms::max_tyre_load_fraction() const {
  return max_of(tyre_load_fraction);
}
double Rms::max_force_N() const {
  return max_of(force_N);
}

double iso8608_velocity_intensity(double gd_n0_m3, double speed_m_per_s) {
  constexpr double n0 = 0.1;
  return 2 * std::numbers::pi * std::numbers::pi * n0 * n0 * gd_n0_m3 * speed_m_per_s;
}

}  // namespace ridelab::control::h2
