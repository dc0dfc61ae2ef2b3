#include "ridelab/analysis/frontier.hpp"

#include "ridelab/evaluation/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/students_t.hpp>

#include "ridelab/analysis/sampled_covariance.hpp"
#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/control/h2.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/model/mechanical.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/run.hpp"

namespace ridelab::analysis {
namespace {

namespace h2 = control::h2;
using Eigen::Index;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const model::MechanicalPlant& mechanical(const model::Plant& p) {
  const auto* m = dynamic_cast<const model::MechanicalPlant*>(&p);
  if (!m) throw std::invalid_argument("the plant is not a linear mechanical plant");
  return *m;
}

std::string mm(double m) {
  return shown_number(m * 1e3) + " mm";
}

PassivePoint passive_point(const model::VehicleSpec& v, double scale, const std::string& signal,
                           double intensity, double leak_hz) {
  const model::VehicleSpec scaled = with_damping_scaled(v, scale);
  const auto plant = model::make_plant(scaled);
  const h2::DesignModel d = h2::design_model(mechanical(*plant), {signal, true, leak_hz});
  const h2::Rms r = h2::closed_loop_rms(d, {}, intensity);
  PassivePoint p;
  p.damping_scale = scale;
  p.damping_N_s_per_m = suspension_damping(scaled);
  p.travel_rms_m = r.max_travel_m();
  p.aw_m_s2 = r.aw_m_s2;
  p.tyre_load_rms_fraction = r.max_tyre_load_fraction();
  p.accel_rms_m_s2 = r.accel_m_s2;
  return p;
}

// One LQR design and its exact RMS values; nullopt when the solve fails.
std::optional<FrontierPoint> design(const h2::DesignModel& d, double intensity, double q_travel,
                                    double q_tyre, double r_force) {
  h2::Weights w;
  w.q_accel = 1;
  w.wk = true;
  w.q_travel = q_travel;
  w.q_tyre = q_tyre;
  w.r_force = r_force;
  try {
    const h2::Rms r = h2::closed_loop_rms(d, h2::lqr_gain(d, w), intensity);
    FrontierPoint p;
    p.travel_rms_m = r.max_travel_m();
    p.aw_m_s2 = r.aw_m_s2;
    p.tyre_load_rms_fraction = r.max_tyre_load_fraction();
    p.force_rms_N = r.max_force_N();
    p.accel_rms_m_s2 = r.accel_m_s2;
    p.q_travel = q_travel;
    p.q_tyre = q_tyre;
    if (!std::isfinite(p.aw_m_s2) || !std::isfinite(p.travel_rms_m)) return std::nullopt;
    return p;
  } catch (const linalg::SolveError&) {
    return std::nullopt;
  }
}

// The design at q_travel with the least q_tyre (bisection on log q_tyre) whose tyre load is at
// most `tyre_limit`; nullopt when none up to q_tyre = q_scale 1e12 is.
std::optional<FrontierPoint> constrained_design(const h2::DesignModel& d, double intensity,
                                                double q_travel, double q_scale, double tyre_limit,
                                                double r_force, std::size_t& designs) {
  const auto feasible = [&](const std::optional<FrontierPoint>& p) {
    return p && p->tyre_load_rms_fraction <= tyre_limit;
  };
  ++designs;
  std::optional<FrontierPoint> at_zero = design(d, intensity, q_travel, 0, r_force);
  if (feasible(at_zero)) return at_zero;
  // the first decade of q_tyre that meets the limit
  double lo = 0, hi = q_scale * 1e-4;
  std::optional<FrontierPoint> best;
  for (int k = 0; k < 17; ++k, lo = hi, hi *= 10) {
    ++designs;
    best = design(d, intensity, q_travel, hi, r_force);
    if (feasible(best)) break;
    best.reset();
  }
  if (!best) return std::nullopt;
  // lo infeasible (or 0), hi feasible: halve the log interval to a ratio of 1 + 1e-6
  if (lo == 0) lo = hi * 1e-4;
  while (hi / lo > 1 + 1e-6) {
    const double mid = std::sqrt(lo * hi);
    ++designs;
    std::optional<FrontierPoint> p = design(d, intensity, q_travel, mid, r_force);
    if (feasible(p)) {
      hi = mid;
      best = p;
    } else {
      lo = mid;
    }
  }
  return best;
}

// Non-dominated in (travel, a_w), both to be small, sorted by travel: a_w strictly falling.
std::vector<FrontierPoint> pareto(std::vector<FrontierPoint> all) {
  std::sort(all.begin(), all.end(), [](const FrontierPoint& a, const FrontierPoint& b) {
    return a.travel_rms_m != b.travel_rms_m ? a.travel_rms_m < b.travel_rms_m
                                            : a.aw_m_s2 < b.aw_m_s2;
  });
  std::vector<FrontierPoint> kept;
  for (const FrontierPoint& p : all) {
    if (!kept.empty() && p.travel_rms_m == kept.back().travel_rms_m) continue;
    if (!kept.empty() && p.aw_m_s2 >= kept.back().aw_m_s2) continue;  // dominated
    kept.push_back(p);
  }
  return kept;
}

double total_mass_kg(const h2::DesignModel& d) {
  double load = 0;
  for (double l : d.static_load_N)
    load += l;
  return load / model::kGravity_m_s2;
}

}  // namespace

double road_velocity_intensity(const scenario::Scenario& s) {
  const auto* iso = std::get_if<road::Iso8608Road>(&s.road);
  if (!iso || !iso->profile)
    throw scenario::ScenarioError(
        s.path, 0, "road.kind",
        "the frontier needs an ISO 8608 road (kind = \"iso8608\": a white road velocity), not \"" +
            road::kind_name(s.road) + "\"");
  return scenario::design_road_intensity(s.road, s.road_speed_m_per_s);  // the ISO road's own
}

void check_frontier_scenario(const scenario::Scenario& s) {
  (void)road_velocity_intensity(s);
  const auto plant = model::make_plant(s.vehicle);
  const auto* m = dynamic_cast<const model::MechanicalPlant*>(plant.get());
  if (!m)
    throw scenario::ScenarioError(s.path, 0, "vehicle.model",
                                  "the frontier needs a linear mechanical plant; \"" +
                                      model::kind_name(s.vehicle) + "\" is not one");
  if (!m->linear())
    throw scenario::ScenarioError(
        s.path, 0, "vehicle.cargo.restrained",
        "unrestrained cargo makes the plant nonlinear (it can leave the floor): the frontier's "
        "exact covariances need a linear plant; set vehicle.cargo.restrained = true");
  // the covariances of a motion that never settles are infinite (SLICOT's Lyapunov solver
  // refuses them): a spring rate or both dampings of 0 leave a mode on the imaginary axis
  const Eigen::VectorXcd poles =
      Eigen::EigenSolver<Eigen::MatrixXd>(model::state_space(m->in_contact_model()).A, false)
          .eigenvalues();
  for (const std::complex<double>& p : poles)
    if (!(p.real() < -1e-9 * (1 + std::abs(p))))
      throw scenario::ScenarioError(
          s.path, 0, "vehicle",
          "the passive car is not asymptotically stable (a mode at s = " + shown_number(p.real()) +
              (p.imag() == 0 ? "" : " +/- " + shown_number(std::abs(p.imag())) + "i") +
              " rad/s never settles: a spring rate of 0, or no damping): the frontier's "
              "covariances would be infinite; give the vehicle's springs and dampers positive "
              "values");
}

void FrontierOptions::validate() const {
  if (!std::isfinite(r_force) || r_force < 0)
    throw FieldError("r_force", "must be a finite number >= 0 (0: the default rule), got " +
                                    shown_number(r_force));
  if (points_per_decade < 1 || points_per_decade > 100)
    throw FieldError("points_per_decade", "must be 1 ... 100");
  if (!(decades_below >= 0 && decades_below <= 12 && decades_above >= 0 && decades_above <= 12))
    throw FieldError("decades", "decades_below and decades_above must be 0 ... 12");
  if (!(damping_scale_min > 0 && damping_scale_max > damping_scale_min &&
        std::isfinite(damping_scale_max)))
    throw FieldError("damping_scale", "must be 0 < damping_scale_min < damping_scale_max");
  if (damping_points < 3 || damping_points > 10000)
    throw FieldError("damping_points", "must be 3 ... 10000");
  if (!(road_leak_hz >= 0 && road_leak_hz < 0.1))
    throw FieldError("road_leak_hz",
                     "must be 0 (relative coordinates: exact) or below 0.1 Hz, got " +
                         shown_number(road_leak_hz));
}

model::VehicleSpec with_damping_scaled(const model::VehicleSpec& vehicle, double scale) {
  model::VehicleSpec v = vehicle;
  struct Visitor {
    double s;
    void operator()(model::QuarterCarParams& p) const { p.damping_N_s_per_m *= s; }
    void operator()(model::QuarterCarCargoParams& p) const { p.car.damping_N_s_per_m *= s; }
    void operator()(model::HalfCarParams& p) const {
      p.front.damping_N_s_per_m *= s;
      p.rear.damping_N_s_per_m *= s;
    }
  };
  std::visit(Visitor{scale}, v);
  return v;
}

std::vector<double> suspension_damping(const model::VehicleSpec& vehicle) {
  struct Visitor {
    std::vector<double> operator()(const model::QuarterCarParams& p) const {
      return {p.damping_N_s_per_m};
    }
    std::vector<double> operator()(const model::QuarterCarCargoParams& p) const {
      return {p.car.damping_N_s_per_m};
    }
    std::vector<double> operator()(const model::HalfCarParams& p) const {
      return {p.front.damping_N_s_per_m, p.rear.damping_N_s_per_m};
    }
  };
  return std::visit(Visitor{}, vehicle);
}

Frontier frontier(const model::VehicleSpec& vehicle, double intensity, const FrontierOptions& o) {
  o.validate();
  if (!(intensity > 0) || !std::isfinite(intensity))
    throw std::invalid_argument("the road velocity intensity must be a positive number");
  const auto plant = model::make_plant(vehicle);
  const h2::DesignModel d = h2::design_model(mechanical(*plant), {o.signal, true, o.road_leak_hz});

  Frontier f;
  f.signal = d.comfort_signal;
  f.intensity_m2_s3 = intensity;
  f.road_leak_hz = o.road_leak_hz;
  const double mass = total_mass_kg(d);
  f.r_force = o.r_force > 0 ? o.r_force : (0.1 / mass) * (0.1 / mass);
  f.passive = passive_point(vehicle, 1.0, o.signal, intensity, o.road_leak_hz);

  // q_travel around the scale that makes both terms alike at the passive car
  const double q0 = std::pow(f.passive.aw_m_s2 / f.passive.travel_rms_m, 2);
  const double tyre_limit = f.passive.tyre_load_rms_fraction;
  const double step = 1.0 / static_cast<double>(o.points_per_decade);
  std::vector<FrontierPoint> all;
  std::size_t failed = 0;
  const auto run = [&](double e) {
    const auto p = constrained_design(d, intensity, q0 * std::pow(10.0, e), q0, tyre_limit,
                                      f.r_force, f.designs);
    if (p)
      all.push_back(*p);
    else
      ++failed;
  };
  double lo = -o.decades_below, hi = o.decades_above;
  for (double e = lo; e <= hi + 1e-9; e += step)
    run(e);
  const auto travel_span = [&](bool low) {
    double t = low ? std::numeric_limits<double>::infinity() : 0.0;
    for (const auto& p : all)
      t = low ? std::min(t, p.travel_rms_m) : std::max(t, p.travel_rms_m);
    return t;
  };
  // widen while the travel still moves: at small q_travel it stops growing where the design
  // of least a_w needs no more (the force penalty binds), at large q_travel where the tyre
  // limit does
  for (std::size_t k = 0; k < o.max_extra_decades; ++k) {
    const double before = travel_span(true);
    if (!(before > 0.5 * f.passive.travel_rms_m)) break;
    for (double e = hi + step; e <= hi + 1 + 1e-9; e += step)
      run(e);
    hi += 1;
    if (travel_span(true) > before * (1 - 1e-3)) break;
  }
  for (std::size_t k = 0; k < o.max_extra_decades; ++k) {
    const double before = travel_span(false);
    if (!(before < 2 * f.passive.travel_rms_m)) break;
    for (double e = lo - step; e >= lo - 1 - 1e-9; e -= step)
      run(e);
    lo -= 1;
    if (travel_span(false) < before * (1 + 1e-3)) break;
  }
  f.points = pareto(all);
  if (failed)
    f.notes.push_back(std::to_string(failed) +
                      " q_travel values gave no design within the tyre load (or a failed solve) "
                      "and are left out");
  if (!f.points.empty()) {
    if (f.points.back().travel_rms_m < 2 * f.passive.travel_rms_m)
      f.notes.push_back(
          "the frontier ends at " + mm(f.points.back().travel_rms_m) + " of travel (a_w " +
          shown_number(f.points.back().aw_m_s2) + " m/s^2, q_travel down to " +
          shown_number(q0 * std::pow(10.0, lo)) +
          "): the design of least a_w under this force penalty needs no more, so more travel "
          "buys nothing (beyond it the least a_w stays at that value; the excess of a "
          "controller there is left NaN)");
    if (f.points.front().travel_rms_m > 0.5 * f.passive.travel_rms_m)
      f.notes.push_back("the frontier's smallest travel is " + mm(f.points.front().travel_rms_m));
  }

  // the price of the force penalty: at the passive travel with r_force / kSmallPenaltyFactor
  // (bisection on log q_travel: the travel falls as q_travel grows)
  {
    const double r_small = f.r_force / kSmallPenaltyFactor, target = f.passive.travel_rms_m;
    FrontierPoint& s = f.small_penalty_at_passive_travel;
    s.travel_rms_m = target;
    s.aw_m_s2 = s.force_rms_N = s.accel_rms_m_s2 = s.tyre_load_rms_fraction = s.q_travel =
        s.q_tyre = kNaN;
    double qlo = std::log(q0) - 12 * std::log(10.0), qhi = std::log(q0) + 12 * std::log(10.0);
    std::optional<FrontierPoint> best;
    for (int k = 0; k < 60 && qhi - qlo > 1e-7; ++k) {
      const double mid = (qlo + qhi) / 2;
      const auto p =
          constrained_design(d, intensity, std::exp(mid), q0, tyre_limit, r_small, f.designs);
      if (!p) {
        qhi = mid;  // a large q_travel the tyre limit cannot meet: travel goes down with it
        continue;
      }
      if (p->travel_rms_m > target)
        qlo = mid;
      else
        qhi = mid;
      best = p;
    }
    if (best && std::abs(best->travel_rms_m / target - 1) < 1e-3) s = *best;
  }

  // the optimal-passive curve, then the minimum refined by golden section on log scale
  const double l0 = std::log(o.damping_scale_min), l1 = std::log(o.damping_scale_max);
  for (std::size_t i = 0; i < o.damping_points; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(o.damping_points - 1);
    f.passive_curve.push_back(
        passive_point(vehicle, std::exp(l0 + t * (l1 - l0)), o.signal, intensity, o.road_leak_hz));
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < f.passive_curve.size(); ++i)
    if (f.passive_curve[i].aw_m_s2 < f.passive_curve[best].aw_m_s2) best = i;
  double a = std::log(f.passive_curve[best == 0 ? 0 : best - 1].damping_scale);
  double b =
      std::log(f.passive_curve[std::min(best + 1, f.passive_curve.size() - 1)].damping_scale);
  const double g = (std::sqrt(5.0) - 1) / 2;
  const auto at = [&](double ls) {
    return passive_point(vehicle, std::exp(ls), o.signal, intensity, o.road_leak_hz);
  };
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  PassivePoint p1 = at(x1), p2 = at(x2);
  for (int k = 0; k < 40 && b - a > 1e-7; ++k) {
    if (p1.aw_m_s2 < p2.aw_m_s2) {
      b = x2, x2 = x1, p2 = p1, x1 = b - g * (b - a), p1 = at(x1);
    } else {
      a = x1, x1 = x2, p1 = p2, x2 = a + g * (b - a), p2 = at(x2);
    }
  }
  f.optimal_passive = p1.aw_m_s2 < p2.aw_m_s2 ? p1 : p2;
  if (f.passive_curve[best].aw_m_s2 < f.optimal_passive.aw_m_s2)
    f.optimal_passive = f.passive_curve[best];
  if (best == 0 || best + 1 == f.passive_curve.size())
    f.notes.push_back("the least passive a_w is at the end of the damping range (scale " +
                      shown_number(f.passive_curve[best].damping_scale) + ")");
  if (f.points.empty())
    throw std::invalid_argument(
        "no LQR design of the sweep could be solved for the comfort signal " + f.signal +
        " with r_force " + shown_number(f.r_force) +
        " (an r_force far too small, or a signal the actuators cannot reach): there is no "
        "frontier to draw");
  return f;
}

FrontierPoint point_at_travel(const std::vector<FrontierPoint>& pts, double travel) {
  FrontierPoint r;
  r.travel_rms_m = travel;
  r.aw_m_s2 = r.tyre_load_rms_fraction = r.force_rms_N = r.accel_rms_m_s2 = r.q_travel = r.q_tyre =
      kNaN;
  if (pts.empty() || !(travel >= pts.front().travel_rms_m) || !(travel <= pts.back().travel_rms_m))
    return r;
  auto it = std::lower_bound(pts.begin(), pts.end(), travel,
                             [](const FrontierPoint& p, double t) { return p.travel_rms_m < t; });
  if (it->travel_rms_m == travel) {
    r = *it;
    return r;
  }
  const FrontierPoint& p0 = *(it - 1);
  const FrontierPoint& p1 = *it;
  const double t = (std::log(travel) - std::log(p0.travel_rms_m)) /
                   (std::log(p1.travel_rms_m) - std::log(p0.travel_rms_m));
  const auto lerp = [t](double y0, double y1) {
    return std::exp(std::log(y0) + t * (std::log(y1) - std::log(y0)));
  };
  r.aw_m_s2 = lerp(p0.aw_m_s2, p1.aw_m_s2);
  r.tyre_load_rms_fraction = lerp(p0.tyre_load_rms_fraction, p1.tyre_load_rms_fraction);
  r.force_rms_N = lerp(p0.force_rms_N, p1.force_rms_N);
  r.accel_rms_m_s2 = lerp(p0.accel_rms_m_s2, p1.accel_rms_m_s2);
  r.q_travel = lerp(p0.q_travel, p1.q_travel);
  r.q_tyre = p0.q_tyre > 0 && p1.q_tyre > 0 ? lerp(p0.q_tyre, p1.q_tyre) : kNaN;
  return r;
}

double aw_at_travel(const std::vector<FrontierPoint>& pts, double travel) {
  return point_at_travel(pts, travel).aw_m_s2;
}

SimulatedRms simulated_rms(const sim::Trace& trace, const model::MechanicalPlant& plant,
                           const std::string& signal, double from_s) {
  const auto& t = trace.t_s();
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), from_s) - t.begin());
  if (t.size() < first + 8)
    throw std::invalid_argument("fewer than 8 samples after " + shown_number(from_s) + " s");
  const std::size_t n = t.size() - first;
  const auto tail = [&](std::size_t column) {
    return std::span<const double>(trace.column(column)).subspan(first);
  };
  const auto column_of = [&](const std::string& name) {
    const std::size_t i = trace.index(name);
    if (i == sim::Trace::npos) throw std::invalid_argument("the trace has no column " + name);
    return i;
  };
  // the comfort signal: the floor's, or the one asked for (a plant signal, so its column is
  // in the trace)
  const std::size_t sig = signal.empty() ? plant.floor_acceleration() : plant.signal_index(signal);
  if (sig >= plant.signals().size())
    throw std::invalid_argument("the plant has no signal " + signal);
  SimulatedRms r;
  const metrics::AccelerationMetrics a =
      metrics::signal_acceleration_metrics(trace, plant, sig, first);
  r.aw_m_s2 = a.aw;
  r.accel_rms_m_s2 = a.rms;

  // the tyre spring force as a combination of the signals that are pure displacements
  const std::size_t ns = plant.state_size(), nq = ns / 2, m = plant.actuators().size(),
                    c = plant.contacts().size(), w0 = ns + m;
  const auto displacement_part = [&](std::span<const double> row, Eigen::VectorXd& v) {
    v = Eigen::VectorXd::Zero(static_cast<Index>(nq + c));
    double other = 0, scale = 0;
    for (std::size_t k = 0; k < row.size(); ++k) {
      const bool kept = k < nq || (k >= w0 && k < w0 + c);
      if (kept) {
        v[static_cast<Index>(k < nq ? k : nq + k - w0)] = row[k];
        scale = std::max(scale, std::abs(row[k]));
      } else {
        other = std::max(other, std::abs(row[k]));
      }
    }
    return other <= 1e-12 * scale;  // nothing but displacements
  };
  std::vector<std::size_t> pure;
  std::vector<Eigen::VectorXd> pure_rows;
  for (std::size_t k = 0; k < plant.signals().size(); ++k) {
    Eigen::VectorXd v;
    const auto row = plant.output_row(k);
    if (!row.empty() && displacement_part(row, v) && v.norm() > 0) {
      pure.push_back(k);
      pure_rows.push_back(v);
    }
  }
  Eigen::MatrixXd basis(static_cast<Index>(nq + c), static_cast<Index>(pure.size()));
  for (std::size_t k = 0; k < pure.size(); ++k)
    basis.col(static_cast<Index>(k)) = pure_rows[k];

  for (const model::Corner& corner : plant.corners()) {
    const double static_load = corner.static_load_N;
    r.travel_rms_m = std::max(
        r.travel_rms_m, metrics::rms(tail(column_of(plant.signals()[corner.deflection].name))));
    r.force_rms_N =
        std::max(r.force_rms_N, metrics::rms(tail(column_of(plant.signals()[corner.force].name))));
    const auto tyre = tail(column_of(plant.signals()[corner.tyre_force].name));
    r.tyre_load_dynamic_rms_fraction =
        std::max(r.tyre_load_dynamic_rms_fraction, metrics::rms(tyre) / static_load);
    Eigen::VectorXd target;
    (void)displacement_part(plant.output_row(corner.tyre_force), target);
    bool formed = false;
    if (!pure.empty()) {
      const Eigen::VectorXd alpha = basis.colPivHouseholderQr().solve(target);
      if ((basis * alpha - target).norm() <= 1e-9 * target.norm()) {
        std::vector<double> spring(n, 0.0);
        for (std::size_t k = 0; k < pure.size(); ++k) {
          const double ak = alpha[static_cast<Index>(k)];
          if (ak == 0) continue;
          const auto col = tail(column_of(plant.signals()[pure[k]].name));
          for (std::size_t i = 0; i < n; ++i)
            spring[i] += ak * col[i];
        }
        r.tyre_load_rms_fraction =
            std::max(r.tyre_load_rms_fraction, metrics::rms(spring) / static_load);
        formed = true;
      }
    }
    if (!formed) {
      r.tyre_spring = false;
      r.tyre_load_rms_fraction =
          std::max(r.tyre_load_rms_fraction, metrics::rms(tyre) / static_load);
    }
  }
  return r;
}

namespace {

// Seven e-folds of the vehicle's slowest mode (10 s when it has none to read).
double seven_e_folds_s(const model::VehicleSpec& vehicle) {
  const auto plant = model::make_plant(vehicle);
  const auto* mp = dynamic_cast<const model::MechanicalPlant*>(plant.get());
  const double slowest = mp ? model::slowest_decay_per_s(mp->in_contact_model()) : 0.0;
  return slowest > 0 ? 7 / slowest : 10.0;
}

}  // namespace

void PlacementOptions::validate() const {
  if (!(precision_pp > 0) || !std::isfinite(precision_pp))
    throw FieldError("precision", "must be a positive number of percentage points, got " +
                                      shown_number(precision_pp));
  // the regression on [1, passive a_w, passive travel] needs n > 3 for its t quantile, and a
  // few more for leverages below 1
  if (min_seeds < 6 || max_seeds < min_seeds || max_seeds > 10000)
    throw FieldError("seeds", "must be 6 <= min_seeds <= max_seeds <= 10000");
}

namespace {

// Student's t at 97.5% with `dof` degrees of freedom (a two-sided 95% interval).
double t975(std::size_t dof) {
  return boost::math::quantile(boost::math::students_t(static_cast<double>(dof)), 0.975);
}

// The means of the columns of Y (a_w, travel per sample) and their covariance, plain and with
// the control variates X (the passive car's a_w and travel on the same samples, of known means
// mu): the regression estimator, the intercept of Y on [1, X - mu] (Glasserman, Monte Carlo
// Methods in Financial Engineering, 4.1). Its covariance is the HC3 sandwich (MacKinnon & White,
// J. Econometrics 29, 1985), which holds when the residuals' spread varies with X, as it does
// for a saturating or switching controller (the plain sigma^2 [(Z'Z)^-1]_00 then gave intervals
// a third too narrow in the seed study of tests/analysis/placement_test.cpp).
struct Means {
  Eigen::Vector2d mean;
  Eigen::Matrix2d cov;  ///< of the mean
  std::size_t dof = 0;
};
Means plain_means(const Eigen::MatrixXd& Y) {
  const Index n = Y.rows();
  Means m;
  m.mean = Y.colwise().mean().transpose();
  const Eigen::MatrixXd c = Y.rowwise() - m.mean.transpose();
  m.cov = (c.transpose() * c) / static_cast<double>((n - 1) * n);
  m.dof = static_cast<std::size_t>(n - 1);
  return m;
}
Means cv_means(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& X, const Eigen::Vector2d& mu) {
  const Index n = Y.rows();
  Eigen::MatrixXd Z(n, 3);
  Z.col(0).setOnes();
  Z.rightCols(2) = X.rowwise() - mu.transpose();
  const Eigen::MatrixXd ZtZi = (Z.transpose() * Z).inverse();
  const Eigen::MatrixXd B = ZtZi * Z.transpose() * Y;
  const Eigen::MatrixXd R = Y - Z * B;
  // the intercept's weights per sample, a = [(Z'Z)^-1 Z']_0, and the leverages h_i
  const Eigen::RowVectorXd a = ZtZi.row(0) * Z.transpose();
  Means m;
  m.mean = B.row(0).transpose();
  m.cov.setZero();
  for (Index i = 0; i < n; ++i) {
    const double h = Z.row(i) * ZtZi * Z.row(i).transpose();
    const double w = a[i] / (1 - h);
    m.cov += w * w * R.row(i).transpose() * R.row(i);
  }
  m.dof = static_cast<std::size_t>(n - 3);
  return m;
}

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

double excess_of(const Frontier& f, double aw, double travel) {
  const double at = aw_at_travel(f.points, travel);
  return std::isnan(at) ? kNaN : 100 * (aw / at - 1);
}

void fill_frontier_terms(ControllerPoint& p, const Frontier& f) {
  const FrontierPoint at = point_at_travel(f.points, p.travel.mean);
  p.aw_frontier_at_travel_m_s2 = at.aw_m_s2;
  p.force_frontier_at_travel_N = at.force_rms_N;
  p.aw_excess_percent = p.excess_percent.mean;
  if (std::isnan(at.aw_m_s2)) {
    p.note = "travel " + mm(p.travel.mean) + " is outside the frontier's range" +
             (f.points.empty() ? std::string(" (no frontier)")
                               : " [" + mm(f.points.front().travel_rms_m) + ", " +
                                     mm(f.points.back().travel_rms_m) + "]");
  } else if (p.rms.tyre_load_rms_fraction > 1.05 * f.passive.tyre_load_rms_fraction) {
    p.note =
        "its tyre load is more than 5% above the passive car's (exact), which the frontier "
        "is held to";
  }
  if (!p.rms.tyre_spring)
    p.note += std::string(p.note.empty() ? "" : "; ") +
              "tyre load is the dynamic tyre force (the spring force could not be formed)";
}

}  // namespace

namespace {

// The road samples' upper band limit [cycle/m]: 100 Hz at the speed, within what the profile's
// grid resolves and, for the exact solver (which sees the road as a cubic over each controller
// period), at most a sixth of the controller rate (sim/resolution.hpp's rule for errors below
// a percent); never below the scenario's own n_max, which its reader accepted.
double sample_n_max(const scenario::Scenario& s, const road::Iso8608Spec& spec, double v) {
  double n = std::min(std::max(spec.n_max, 100 / v), 0.45 / spec.step_m);
  if (s.sim.solver == sim::Solver::exact) n = std::min(n, s.sim.controller_rate_hz / 6 / v);
  return std::max(n, spec.n_max);
}

}  // namespace

Placement::Placement(const scenario::Scenario& s, const Frontier& f, PlacementOptions o)
    : s_(s), f_(f), o_(o) {
  o_.validate();
  (void)road_velocity_intensity(s_);  // an ISO road
  settle_s_ = seven_e_folds_s(s_.vehicle);
  duration_s_ = std::max(s_.sim.duration_s, settle_s_ + 20);
  s_.sim.duration_s = duration_s_;
  const auto& iso = std::get<road::Iso8608Road>(s_.road);
  const road::Iso8608Spec& spec = iso.profile->spec();
  const double v = iso.speed_m_per_s;
  notes_.push_back(
      "simulated controllers: a pilot of " + std::to_string(o_.min_seeds) +
      " road samples each, then as many as their interval says a 95% interval of +/- " +
      shown_number(o_.precision_pp) + " points on the excess needs (at most " +
      std::to_string(o_.max_seeds) + "), " + shown_number(duration_s_) + " s each with the first " +
      shown_number(settle_s_) +
      " s left out (7 e-folds of the slowest mode), the road band widened to " +
      shown_number(std::min(spec.n_min, 0.02 / v) * v) + " - " +
      shown_number(sample_n_max(s_, spec, v) * v) +
      " Hz; each sample paired with the passive car on the same road (a control variate of "
      "known exact value)");
}

scenario::Scenario Placement::sample_scenario(std::size_t k) const {
  scenario::Scenario s = s_;
  const auto& iso = std::get<road::Iso8608Road>(s_.road);
  road::Iso8608Spec spec = iso.profile->spec();
  const double v = iso.speed_m_per_s;
  spec.seed = spec.seed + 7919 * (k + 1);
  spec.n_min = std::min(spec.n_min, 0.02 / v);
  spec.n_max = sample_n_max(s_, spec, v);
  spec.length_m = std::max({spec.length_m, 2 / spec.n_min, 1.05 * duration_s_ * v});
  s.road = road::Iso8608Road{v, std::make_shared<const road::Iso8608Profile>(spec)};
  return s;
}

SimulatedRms Placement::passive_sample(std::size_t k) const {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = passive_.find(k); it != passive_.end()) return it->second;
  }
  scenario::Scenario s = sample_scenario(k);
  s.actuator = control::ActuatorSpec{};  // ideal: the passive car whose exact value is known
  const scenario::ControllerSpec passive{"passive", scenario::PassiveSpec{}};
  const evaluation::Evaluation ev = evaluation::evaluate(s, passive);
  const SimulatedRms r = simulated_rms(ev.trace, mechanical(*ev.plant), f_.signal, settle_s_);
  const std::lock_guard<std::mutex> lock(mutex_);
  passive_[k] = r;  // the same bits whichever thread ran it
  return r;
}

std::optional<ControllerPoint> Placement::place_exactly(const scenario::ControllerSpec& spec,
                                                        std::string& why) const {
  if (!control::make_actuator(s_.actuator)->transparent()) {
    why = "the actuator is not an exact ideal one";
    return std::nullopt;
  }
  scenario::SystemRun run = scenario::prepare_run(s_, spec);
  const auto* mp = dynamic_cast<const model::MechanicalPlant*>(run.plant.get());
  if (!mp || !mp->linear()) {
    why = "the plant is not linear";
    return std::nullopt;
  }
  const h2::DesignModel d = h2::design_model(*mp, {f_.signal, true, f_.road_leak_hz});
  std::vector<const control::Controller*> cs;
  for (const auto& c : run.controllers)
    cs.push_back(c.get());
  const auto loop = sampled_rms(*mp, d, cs, 1 / s_.sim.controller_rate_hz, f_.intensity_m2_s3, why);
  if (!loop) return std::nullopt;
  ControllerPoint p;
  p.name = spec.name;
  p.method = "exact";
  p.rms.aw_m_s2 = loop->rms.aw_m_s2;
  p.rms.accel_rms_m_s2 = loop->rms.accel_m_s2;
  p.rms.travel_rms_m = loop->rms.max_travel_m();
  p.rms.tyre_load_rms_fraction = loop->rms.max_tyre_load_fraction();
  p.rms.tyre_load_dynamic_rms_fraction = kNaN;  // infinite under a white road velocity
  p.rms.force_rms_N = loop->rms.max_force_N();
  p.aw = {p.rms.aw_m_s2, 0};
  p.travel = {p.rms.travel_rms_m, 0};
  p.excess_percent = {excess_of(f_, p.rms.aw_m_s2, p.rms.travel_rms_m), 0};
  fill_frontier_terms(p, f_);
  return p;
}

ControllerPoint Placement::place(const scenario::ControllerSpec& spec) const {
  std::string why;
  if (auto exact = place_exactly(spec, why)) return *exact;
  ControllerPoint p;
  p.name = spec.name;
  p.method = "simulated";
  p.sample_duration_s = duration_s_;
  std::vector<SimulatedRms> runs, refs;
  evaluation::Evaluation ev;
  // the excess of mean a_w and travel, and its 95% half-width (delta method: the frontier's
  // a_w F(t) and its slope at the mean travel)
  const auto excess = [&](const Means& m, double& ci) {
    const double aw = m.mean[0], t = m.mean[1], F = aw_at_travel(f_.points, t);
    if (std::isnan(F)) {
      ci = kNaN;
      return kNaN;
    }
    // the slope by a central difference, one-sided at the frontier's ends
    const double dt = 1e-4 * t;
    double tp = t + dt, tm = t - dt, Fp = aw_at_travel(f_.points, tp),
           Fm = aw_at_travel(f_.points, tm);
    if (std::isnan(Fp)) tp = t, Fp = F;
    if (std::isnan(Fm)) tm = t, Fm = F;
    const double slope = tp > tm ? (Fp - Fm) / (tp - tm) : 0;
    const Eigen::Vector2d g{100 / F, -100 * aw * slope / (F * F)};
    ci = t975(m.dof) * std::sqrt(std::max(0.0, g.dot(m.cov * g)));
    return 100 * (aw / F - 1);
  };
  Means cv, plain;
  double excess_ci = kNaN, plain_ci = kNaN, excess_mean = kNaN;
  const Eigen::Vector2d mu{f_.passive.aw_m_s2, f_.passive.travel_rms_m};
  // two stages (Stein): a pilot of min_seeds samples says how many the precision needs, those
  // are run, and the interval is that of all of them; no look between (a look after every few
  // samples, stopping at the first narrow interval, would stop on the samples that understate
  // the variance and cover the long-run value less often than 95%)
  const auto run_to = [&](std::size_t n) {
    for (std::size_t k = runs.size(); k < n; ++k) {
      refs.push_back(passive_sample(k));  // the passive car on this road
      try {
        evaluation::evaluate_into(ev, sample_scenario(k), spec);
      } catch (const sim::SimulationError& e) {
        throw sim::SimulationError("controller \"" + spec.name + "\": " + e.what());
      }
      runs.push_back(simulated_rms(ev.trace, mechanical(*ev.plant), f_.signal, settle_s_));
    }
    Eigen::MatrixXd Y(ix(n), 2), X(ix(n), 2);
    for (std::size_t i = 0; i < n; ++i) {
      Y.row(ix(i)) << runs[i].aw_m_s2, runs[i].travel_rms_m;
      X.row(ix(i)) << refs[i].aw_m_s2, refs[i].travel_rms_m;
    }
    cv = cv_means(Y, X, mu);
    plain = plain_means(Y);
    excess_mean = excess(cv, excess_ci);
    (void)excess(plain, plain_ci);
  };
  run_to(o_.min_seeds);
  if (!std::isnan(excess_mean) && excess_ci > o_.precision_pp) {
    const double ratio = excess_ci / o_.precision_pp;
    const auto needed = static_cast<std::size_t>(
        std::ceil(static_cast<double>(o_.min_seeds) * ratio * ratio * 1.1));
    run_to(std::min(o_.max_seeds, std::max(needed, o_.min_seeds + 1)));
  }
  p.seeds = runs.size();
  // the plain means of the other columns
  const double dn = static_cast<double>(runs.size());
  for (const SimulatedRms& r : runs) {
    p.rms.accel_rms_m_s2 += r.accel_rms_m_s2 / dn;
    p.rms.tyre_load_rms_fraction += r.tyre_load_rms_fraction / dn;
    p.rms.tyre_load_dynamic_rms_fraction += r.tyre_load_dynamic_rms_fraction / dn;
    p.rms.force_rms_N += r.force_rms_N / dn;
    p.rms.tyre_spring = p.rms.tyre_spring && r.tyre_spring;
  }
  p.aw = {cv.mean[0], t975(cv.dof) * std::sqrt(cv.cov(0, 0))};
  p.travel = {cv.mean[1], t975(cv.dof) * std::sqrt(cv.cov(1, 1))};
  p.rms.aw_m_s2 = p.aw.mean;
  p.rms.travel_rms_m = p.travel.mean;
  p.excess_percent = {excess_mean, excess_ci};
  p.excess_ci95_plain = plain_ci;
  const bool off_range = std::isnan(excess_mean);
  fill_frontier_terms(p, f_);
  if (!off_range && p.excess_percent.ci95 > o_.precision_pp)
    p.note += std::string(p.note.empty() ? "" : "; ") + "the excess's interval is wider than " +
              shown_number(o_.precision_pp) + " points after " + std::to_string(p.seeds) +
              " road samples";
  return p;
}

}  // namespace ridelab::analysis
