#include "ridelab/sim/resolution.hpp"

#include <variant>

#include "ridelab/field_error.hpp"
#include "ridelab/road/content.hpp"

namespace ridelab::sim {

RoadResolution road_resolution(const road::Profile& road, const SimConfig& config) {
  RoadResolution out;
  const road::Content c = road::content(road);
  out.highest_hz = c.highest_hz;
  if (!(c.highest_hz > 0)) return out;
  const bool table = std::holds_alternative<road::Table>(road);
  const double refuse = table ? 1.0 : kRefuseBelowStepsPerPeriod;
  const double warn = table ? 2.0 : kWarnBelowStepsPerPeriod;
  const std::string content =
      "the road's content reaches " + shown_number(c.highest_hz) + " Hz (" + c.what + ")";

  // the integration: RK4's step, or the exact solver's controller period
  double step = 0;
  std::string step_name, step_key;
  if (config.solver == Solver::rk4 || config.solver == Solver::rk4_odeint) {
    step = config.step_s;
    step_name = "RK4 with simulation.step_s = " + shown_number(step) + " s";
    step_key = "simulation.step_s";
  } else if (config.solver == Solver::exact) {
    step = 1 / config.controller_rate_hz;
    step_name = "the exact solver, which sees the road as a cubic over each controller period (" +
                shown_number(step) +
                " s at simulation.controller_rate_hz = " + shown_number(config.controller_rate_hz) +
                ")";
    step_key = "simulation.controller_rate_hz";
  }
  if (step > 0) {
    out.steps_per_period = 1 / (c.highest_hz * step);
    const double n = out.steps_per_period;
    const auto remedies = [&](double need) {
      const double f_limit = 1 / (need * step);
      std::string s =
          step_key == "simulation.step_s"
              ? "use simulation.step_s <= " + shown_number(1 / (need * c.highest_hz)) +
                    " s (a whole fraction of the controller period)"
              : "use simulation.controller_rate_hz >= " + shown_number(need * c.highest_hz) +
                    " or solver = \"rk4\"";
      const std::string road_side = road::content_remedies(road, f_limit);
      if (!road_side.empty()) s += ", or " + road_side;
      return s;
    };
    if (n < refuse) {
      out.verdict = RoadResolution::Verdict::unresolved;
      out.road_key = c.key;
      out.message = content + ", but " + step_name + " takes " + shown_number(n) +
                    (n == 1 ? " step" : " steps") + " per period there; it needs at least " +
                    shown_number(refuse) + " (" + shown_number(warn) +
                    " for errors below a percent): the results would be wrong, not merely "
                    "inaccurate. To resolve it, " +
                    remedies(warn);
      return out;
    }
    if (n < warn)
      out.warnings.push_back(content + ": " + step_name + " takes only " + shown_number(n) +
                             " steps per period there (" + shown_number(warn) +
                             " or more for errors below a percent); the figures may be off by "
                             "percents. To resolve it, " +
                             remedies(warn));
  }
  // the sampling of the controllers and of the recorded trace
  const double nyquist = config.controller_rate_hz / 2;
  if (c.highest_hz > nyquist)
    out.warnings.push_back(
        content + ", above half the controller rate (" + shown_number(nyquist) +
        " Hz at simulation.controller_rate_hz = " + shown_number(config.controller_rate_hz) +
        "): the controllers and the recorded trace, both sampled at that "
        "rate, see it aliased. Use simulation.controller_rate_hz >= " +
        shown_number(2 * c.highest_hz) + ", or " + road::content_remedies(road, nyquist));
  if (!out.warnings.empty()) out.verdict = RoadResolution::Verdict::marginal;
  return out;
}

}  // namespace ridelab::sim
