#include "ridelab/sim/simulate.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/limits.hpp"

#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/road/evaluate_many.hpp"
#include "ridelab/sim/exact_zoh.hpp"
#include "ridelab/sim/linear_rk4.hpp"

namespace ridelab::sim {

std::string to_string(Solver s) {
  switch (s) {
    case Solver::rk4:
      return "rk4";
    case Solver::rk4_odeint:
      return "rk4-odeint";
    case Solver::dopri5:
      return "dopri5";
    case Solver::exact:
      return "exact";
  }
  return "?";
}

void SimConfig::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0)
      throw FieldError(name, "must be a positive number, got " + shown_number(v));
  };
  positive(duration_s, "duration_s");
  positive(step_s, "step_s");
  positive(controller_rate_hz, "controller_rate_hz");
  if (!(dopri5_tolerance > 0))
    throw FieldError("dopri5_tolerance", "must be > 0, got " + shown_number(dopri5_tolerance));
  const double period = 1.0 / controller_rate_hz;
  if (step_s > period * (1 + 1e-12))
    throw FieldError("step_s", "must not exceed the controller period 1/controller_rate_hz = " +
                                   shown_number(period) + " s, got " + shown_number(step_s) + " s");
  const double ratio = period / step_s;
  // the integration steps between two controller samples run without a look at Ctrl-C: a step
  // of 1e-12 s would make one sample take hours
  if (ratio > 1e6)
    throw FieldError("step_s", "must be at least a millionth of the controller period (" +
                                   shown_number(period) + " s), got " + shown_number(step_s) +
                                   " s: " + shown_number(ratio) + " steps per controller sample");
  if (duration_s / step_s > 1e10)
    throw FieldError("step_s", "duration_s / step_s = " + shown_number(duration_s / step_s) +
                                   " integration steps is too many (at most 1e10)");
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio)
    throw FieldError("step_s",
                     "the controller period (1/controller_rate_hz = " + shown_number(period) +
                         " s) must be a whole multiple of step_s (" + shown_number(step_s) + " s)");
  const double n = duration_s * controller_rate_hz;
  if (n > 1e9)
    throw FieldError("duration_s", "duration_s * controller_rate_hz = " + shown_number(n) +
                                       " controller samples is too many (at most 1e9)");
}

std::size_t SimConfig::samples() const {
  return static_cast<std::size_t>(std::llround(duration_s * controller_rate_hz));
}
std::size_t SimConfig::substeps() const {
  return static_cast<std::size_t>(std::llround(1.0 / (controller_rate_hz * step_s)));
}

std::size_t recorded_columns(const model::Plant& plant, const control::ActuatorSpec& actuator) {
  std::size_t n = 1 + plant.signals().size();
  const auto a = control::make_actuator(actuator);
  for (std::size_t i = 0; i < plant.actuators().size(); ++i)
    n += a->columns(plant.corners()[i].prefix, "").size();
  return n;
}

void check_trace_memory(const SimConfig& cfg, std::size_t columns) {
  const double row_bytes = static_cast<double>(columns) * sizeof(double);
  const double bytes = (static_cast<double>(cfg.samples()) + 1) * row_bytes;
  const double cap = static_cast<double>(kMaxTraceBytes);
  if (bytes <= cap) return;
  const double longest_s = std::floor(cap / row_bytes - 1) / cfg.controller_rate_hz;
  char size[64], limit[64];
  std::snprintf(size, sizeof size, "%.3g GiB", bytes / (1 << 30));
  std::snprintf(limit, sizeof limit, "%.3g GiB", cap / (1 << 30));
  throw FieldError("duration_s",
                   shown_number(cfg.duration_s) + " s recorded every controller period (1/" +
                       shown_number(cfg.controller_rate_hz) + " Hz) is " +
                       std::to_string(cfg.samples()) + " samples x " + std::to_string(columns) +
                       " columns x 8 bytes = " + size + ", more than the " + limit +
                       " a run's trace may take (limits.hpp): at this rate duration_s <= " +
                       shown_number(longest_s) +
                       " s; or lower controller_rate_hz (a sample is recorded every controller "
                       "period), or split the run into shorter ones");
}

namespace {

constexpr std::size_t kMaxDopri5StepsPerPeriod = 100000;

void check_state(const std::vector<double>& x, double t, const model::Plant& plant,
                 const std::string& hint) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || std::fabs(x[i]) > 1e6) {
      char buf[240];
      std::snprintf(buf, sizeof buf, "the simulation diverged at t = %.6g s: state %s = %.6g%s", t,
                    plant.state_names()[i].c_str(), x[i],
                    std::isfinite(x[i]) ? " (runaway, beyond 1e6)" : "");
      throw SimulationError(buf + hint);
    }
  }
}

// The road at time t for every contact, each delayed behind the leading one.
class RoadSampler {
 public:
  RoadSampler(const model::Plant& plant, const RoadDrive& drive) : profile_(drive.profile) {
    if (!profile_) throw std::invalid_argument("simulate: no road profile");
    const auto& contacts = plant.contacts();
    double lead = -1e300;
    for (const auto& c : contacts)
      lead = std::max(lead, c.offset_m);
    for (const auto& c : contacts) {
      const double behind = lead - c.offset_m;
      if (behind > 0 && !(drive.speed_m_per_s > 0 && std::isfinite(drive.speed_m_per_s)))
        throw std::invalid_argument(
            "the " + c.name + " contact meets the road " + shown_number(behind) +
            " m behind the leading one: the road needs a travel speed (road.speed_m_per_s)");
      delay_.push_back(behind > 0 ? behind / drive.speed_m_per_s : 0.0);
    }
  }
  void at(double t, model::RoadInput* out) const noexcept {
    for (std::size_t j = 0; j < delay_.size(); ++j)
      out[j] = road::evaluate(*profile_, t - delay_[j]);
  }
  /// at() at each of the times, out[i * size() + j] for contact j: the same values, the
  /// profile's kind dispatched once per contact. `shifted` holds times.size() doubles.
  void at(std::span<const double> times, model::RoadInput* out, double* shifted) const noexcept {
    for (std::size_t j = 0; j < delay_.size(); ++j) {
      for (std::size_t i = 0; i < times.size(); ++i)
        shifted[i] = times[i] - delay_[j];
      road::evaluate_many(*profile_, {shifted, times.size()}, out + j, delay_.size());
    }
  }
  std::size_t size() const noexcept { return delay_.size(); }

 private:
  const road::Profile* profile_;
  std::vector<double> delay_;
};

}  // namespace

void simulate_into(Trace& tr, const model::Plant& plant, const RoadDrive& drive,
                   std::span<control::Controller* const> controllers,
                   const control::ActuatorSpec& actuator_spec, const SimConfig& cfg,
                   const Progress& progress, std::span<const double> initial) {
  cfg.validate();
  const std::size_t nx = plant.state_size(), nu = plant.actuators().size(),
                    ny = plant.signals().size();
  if (controllers.size() != nu)
    throw std::invalid_argument("simulate: " + std::to_string(controllers.size()) +
                                " controllers for " + std::to_string(nu) + " actuators");
  if (!initial.empty() && initial.size() != nx)
    throw std::invalid_argument("simulate: the initial state has the wrong size");
  if (cfg.solver == Solver::exact && !plant.linear())
    throw FieldError("solver", "\"exact\" needs a linear plant; this " + plant.kind() +
                                   " is not (unrestrained cargo): use rk4");
  const RoadSampler road(plant, drive);
  const std::size_t nc = road.size();
  for (auto* c : controllers)
    c->reset();
  std::vector<std::unique_ptr<control::Actuator>> actuators;
  for (std::size_t i = 0; i < nu; ++i)
    actuators.push_back(control::make_actuator(actuator_spec));
  // what a divergence most likely means for this actuator, said after the state that ran away
  const std::string hint =
      nu > 0 ? actuators.front()->divergence_note(cfg.controller_rate_hz) : std::string();
  const std::size_t n = cfg.samples();
  const double dt = 1.0 / cfg.controller_rate_hz;
  const std::size_t m = cfg.substeps();
  const double h = dt / static_cast<double>(m);

  // the columns: t_s, the plant's signals, then each recorded actuator's (control/actuator.hpp)
  // (kept with their capacity when they match)
  std::vector<model::SignalInfo> infos = {{"t_s", "s", "time"}};
  infos.insert(infos.end(), plant.signals().begin(), plant.signals().end());
  std::vector<std::size_t> first_column(nu, 0);
  std::vector<char> recorded(nu, 0);  // an exact ideal actuator has no columns
  for (std::size_t i = 0; i < nu; ++i) {
    first_column[i] = infos.size();
    const model::Corner& c = plant.corners()[i];
    const auto more = actuators[i]->columns(c.prefix, nu > 1 ? c.actuator + " actuator" : "");
    recorded[i] = !more.empty();
    infos.insert(infos.end(), more.begin(), more.end());
  }
  bool same = tr.column_count() == infos.size();
  for (std::size_t i = 0; same && i < infos.size(); ++i)
    same = tr.info(i).name == infos[i].name;
  if (!same) {
    tr.reset();
    for (const auto& s : infos)
      tr.add(s);
  }
  tr.clear_rows();
  try {
    check_trace_memory(cfg, infos.size());  // before the allocation, not a std::bad_alloc
  } catch (const FieldError& e) {
    throw SimulationError(e.field() + ": " + e.message());
  }
  std::vector<std::vector<double>*> cols;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    tr.column(i).reserve(n + 1);
    cols.push_back(&tr.column(i));
  }
  std::vector<double> extra(infos.size());

  std::vector<double> x(nx, 0.0);
  if (!initial.empty()) x.assign(initial.begin(), initial.end());
  std::vector<double> u(nu, 0.0), u_prev(nu, 0.0), seen(ny), y(ny);
  std::vector<model::RoadInput> r(nc), end(nc);
  const bool matrices = plant.linear() && cfg.solver == Solver::rk4;
  // the matrix RK4 takes the road at the stage times of up to kChunk steps at once: point 0 is
  // the chunk's start, then each step's middle and end (times: the points after the start).
  // A chunk's steps are one composed map (HeldRk4), and the last chunk of a period its own.
  constexpr std::size_t kChunk = 64;
  const std::size_t chunk = std::min(m, kChunk);
  std::optional<HeldRk4> held, held_rest;
  std::vector<model::RoadInput> stages;
  std::vector<double> stage_times, shifted;
  if (matrices) {
    const LinearRk4 linear_rk4(plant, h);
    held.emplace(linear_rk4, chunk);
    if (m % chunk != 0) held_rest.emplace(linear_rk4, m % chunk);
    stages.resize((2 * chunk + 1) * nc);
    stage_times.resize(2 * chunk);
    shifted.resize(2 * chunk);
  }
  std::optional<ExactZoh> exact;
  if (cfg.solver == Solver::exact) {
    const auto ss = model::state_space(*plant.linear());
    exact.emplace(ss.A, ss.B, ss.E, dt);
  }
  using State = std::vector<double>;
  boost::numeric::odeint::runge_kutta4<State> rk4;
  auto dopri =
      boost::numeric::odeint::make_controlled(cfg.dopri5_tolerance, cfg.dopri5_tolerance,
                                              boost::numeric::odeint::runge_kutta_dopri5<State>());
  std::vector<model::RoadInput> rr(nc);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if ((k & 4095) == 0 && k > 0) {
      throw_if_interrupted();
      if (progress) progress(k, n + 1);
    }
    check_state(x, t, plant, hint);
    road.at(t, r.data());
    plant.observe(x.data(), u_prev.data(), r.data(), seen.data());
    for (std::size_t i = 0; i < nu; ++i) {
      const model::Corner& c = plant.corners()[i];
      control::Measurement meas;
      meas.t_s = t;
      meas.deflection_m = seen[c.deflection];
      meas.velocity_m_per_s = seen[c.velocity];
      meas.acceleration_m_per_s2 = seen[c.acceleration];
      meas.body_velocity_m_per_s = seen[c.body_velocity];
      meas.body_acceleration_m_per_s2 = seen[c.body_acceleration];
      meas.wheel_velocity_m_per_s = seen[c.wheel_velocity];
      meas.wheel_acceleration_m_per_s2 = seen[c.wheel_acceleration];
      meas.signals = seen;
      meas.state = x;
      const double demanded = controllers[i]->force_N(meas, dt);
      if (!std::isfinite(demanded)) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "the controller returned a non-finite force (%g) at t = %.6g s%s%s", demanded,
                      t, nu > 1 ? " at the " : "",
                      nu > 1 ? (c.actuator + " actuator").c_str() : "");
        throw SimulationError(buf);
      }
      // a damper gives what it can at this motion, a stack what its line allows (actuator.hpp)
      try {
        u[i] = actuators[i]->apply(demanded, {meas.deflection_m, meas.velocity_m_per_s}, dt);
      } catch (const control::ActuatorError& e) {
        char at[80];
        std::snprintf(at, sizeof at, "at t = %.6g s: ", t);
        throw SimulationError(at + std::string(e.what()));
      }
      if (!std::isfinite(u[i])) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the %s actuator gave a non-finite force (%g) at t = %.6g s for a demand of "
                      "%g N",
                      actuator_spec.name().c_str(), u[i], t, demanded);
        throw SimulationError(buf);
      }
      if (recorded[i]) actuators[i]->record(extra.data() + first_column[i]);
    }
    plant.observe_both(x.data(), u_prev.data(), u.data(), r.data(), seen.data(), y.data());
    cols[0]->push_back(t);
    for (std::size_t i = 0; i < ny; ++i)
      cols[i + 1]->push_back(y[i]);
    for (std::size_t i = ny + 1; i < cols.size(); ++i)
      cols[i]->push_back(extra[i]);
    u_prev = u;
    if (k == n) {
      if (progress) progress(n + 1, n + 1);
      break;
    }
    auto rhs = [&](const State& s, State& ds, double tt) {
      ds.resize(nx);
      road.at(tt, rr.data());
      plant.derivatives(s.data(), u.data(), rr.data(), ds.data());
    };
    if (matrices) {
      // the road at each step's start (t + j h), middle and end; the end is the next step's start
      std::copy(r.begin(), r.end(), stages.begin());
      for (std::size_t j0 = 0; j0 < m; j0 += chunk) {
        const std::size_t q = std::min(chunk, m - j0);
        for (std::size_t s = 0; s < q; ++s) {
          const double tj = t + static_cast<double>(j0 + s) * h;
          stage_times[2 * s] = tj + h / 2;
          stage_times[2 * s + 1] = tj + h;
        }
        road.at({stage_times.data(), 2 * q}, stages.data() + nc, shifted.data());
        (q == chunk ? *held : *held_rest).apply(x.data(), u.data(), stages.data());
        std::copy_n(stages.begin() + static_cast<std::ptrdiff_t>(2 * q * nc), nc, stages.begin());
      }
    } else if (exact) {
      road.at(t + dt, end.data());
      exact->step(x, u, r, end);
    } else if (cfg.solver == Solver::dopri5) {
      // the force jumps at each sample: the adaptive integration restarts there. A plant too
      // stiff for it (a very light cargo on stiff packaging) would take ever smaller steps: a
      // bounded number per period, and Ctrl-C heard between them.
      std::size_t steps = 0;
      const auto observer = [&](const State&, double tt) {
        if ((++steps & 1023) == 0) throw_if_interrupted();
        if (steps > kMaxDopri5StepsPerPeriod) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "dopri5 needed more than %zu steps in the controller period at t = %.6g "
                        "s: the plant is too stiff for it; use rk4 with a smaller step_s",
                        kMaxDopri5StepsPerPeriod, tt);
          throw SimulationError(buf);
        }
      };
      boost::numeric::odeint::integrate_adaptive(dopri, rhs, x, t, t + dt, h, observer);
    } else {
      // fixed step; each step's start time computed as t + j h
      for (std::size_t j = 0; j < m; ++j)
        rk4.do_step(rhs, x, t + static_cast<double>(j) * h, h);
    }
  }
}

Trace simulate(const model::Plant& plant, const RoadDrive& road,
               std::span<control::Controller* const> controllers,
               const control::ActuatorSpec& actuator, const SimConfig& config,
               const Progress& progress) {
  Trace tr;
  simulate_into(tr, plant, road, controllers, actuator, config, progress);
  return tr;
}

Trace simulate(const model::QuarterCarParams& p, const road::Profile& road,
               control::Controller& controller, const control::ActuatorSpec& actuator,
               const SimConfig& cfg, model::State x, const Progress& progress) {
  Trace tr;
  simulate_into(tr, p, road, controller, actuator, cfg, x, progress);
  return tr;
}

void simulate_into(Trace& tr, const model::QuarterCarParams& p, const road::Profile& road,
                   control::Controller& controller, const control::ActuatorSpec& actuator,
                   const SimConfig& cfg, model::State x, const Progress& progress) {
  cfg.validate();
  p.validate();
  const auto plant = model::quarter_car_plant(p);
  control::Controller* one[] = {&controller};
  // the plant's state is [x1, x2, x1', x2']
  const double initial[] = {x[model::kBodyPos], x[model::kWheelPos], x[model::kBodyVel],
                            x[model::kWheelVel]};
  simulate_into(tr, *plant, {&road, 0.0}, one, actuator, cfg, progress, initial);
}

}  // namespace ridelab::sim
