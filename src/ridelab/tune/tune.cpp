// A tune's variables and its run: validation, the starting point, the optimiser's problem.
#include "ridelab/tune/tune.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/scenario/input_scale_edit.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"

#include "ridelab/tune/detail.hpp"

namespace ridelab::tune {
namespace fs = std::filesystem;
using namespace detail;
namespace {

// The overrides for a decision vector. input_scale.K edits one element of the array.
std::vector<scenario::Override> overrides_for(const TuneSpec& t, const scenario::Scenario& base,
                                              const std::vector<double>& x) {
  std::vector<scenario::Override> ov;
  const scenario::ControllerSpec* c = scenario::find_controller(base, t.controller);
  scenario::InputScaleEdits in_scale;
  for (std::size_t i = 0; i < t.variables.size(); ++i) {
    const std::string& k = t.variables[i].key;
    const std::string key = "controllers." + t.controller + "." + k;
    if (k.rfind("input_scale.", 0) == 0) {
      if (!c || !in_scale.set(*c, std::stoul(k.substr(12)), x[i]))  // run_tune checked it
        throw std::out_of_range(key + ": no such element");
      continue;
    }
    ov.push_back({key, shortest_number(x[i])});
  }
  for (auto& o : in_scale.overrides())
    ov.push_back(std::move(o));
  return ov;
}

}  // namespace

VariableText split_variable(const std::string& text, bool log_suffix) {
  VariableText v;
  const auto eq = text.find('=');
  v.has_equals = eq != std::string::npos;
  if (!v.has_equals) return v;
  v.key = trim_blanks(text.substr(0, eq));
  std::string rest = text.substr(eq + 1);
  if (log_suffix && rest.size() > 4 && rest.substr(rest.size() - 4) == ":log") {
    v.log = true;
    rest.resize(rest.size() - 4);
  }
  const auto colon = rest.find(':');
  v.has_colon = colon != std::string::npos;
  if (!v.has_colon) return v;
  v.lo = trim_blanks(rest.substr(0, colon));
  v.hi = trim_blanks(rest.substr(colon + 1));
  return v;
}

Variable parse_variable(const std::string& text, const Spelling& spelling) {
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  const VariableText parts = split_variable(text, false);
  if (!parts.has_equals || !parts.has_colon)
    throw std::invalid_argument(flag("var") + " '" + text + "': expected KEY=LO:HI");
  Variable v;
  v.key = parts.key;
  if (v.key.empty()) throw std::invalid_argument(flag("var") + " '" + text + "': the key is empty");
  v.lo = parse_number(parts.lo, flag("var") + " " + v.key + " low bound");
  v.hi = parse_number(parts.hi, flag("var") + " " + v.key + " high bound");
  if (!(v.lo < v.hi))
    throw std::invalid_argument(flag("var") + " " + v.key +
                                ": the low bound must be below the high one");
  return v;
}

std::map<std::string, double> run_metrics(const scenario::Scenario& s,
                                          const scenario::ControllerSpec& c,
                                          const analysis::Placement* placement) {
  thread_local evaluation::Evaluation ev;  // its trace's storage reused
  evaluation::evaluate_into(ev, s, c);
  std::map<std::string, double> m;
  for (auto& [name, v] : ev.values())
    m[name] = v;
  if (placement) {
    // ridelab frontier's estimator, the same bits: exact for a linear law, else the road
    // samples (the same ones for every candidate: common random numbers)
    const analysis::ControllerPoint p = placement->place(c);
    m["aw_frontier_at_travel_m_s2"] = p.aw_frontier_at_travel_m_s2;
    m["aw_excess_percent"] = p.aw_excess_percent;  // NaN off the frontier's range
  }
  return m;
}

analysis::PlacementOptions tune_placement_options() {
  return {};
}

namespace {
// The frontier of the scenario's vehicle and road, when an objective or a constraint reads a
// metric that needs it (computed once: the controller's keys do not change it).
std::shared_ptr<const analysis::Placement> frontier_if_needed(const TuneSpec& t,
                                                              const scenario::Scenario& base) {
  bool needed = false;
  for (const char* name : kFrontierMetrics) {
    for (const auto& o : t.objectives)
      needed = needed || o.text().find(name) != std::string::npos;
    for (const auto& c : t.constraints)
      needed = needed || c.metric == name;
  }
  if (!needed) return nullptr;
  try {
    analysis::check_frontier_scenario(base);
  } catch (const scenario::ScenarioError& e) {
    throw std::invalid_argument(std::string("aw_excess_percent needs the frontier, which needs ") +
                                "an ISO 8608 road and a linear vehicle: " + e.what());
  }
  return std::make_shared<const analysis::Placement>(
      base, analysis::frontier(base.vehicle, analysis::road_velocity_intensity(base)),
      tune_placement_options());
}
}  // namespace

TuneResult run_tune(const TuneSpec& t, const TuneHooks& hooks) {
  const auto flag = [&](const char* name) { return spell(t.options.spelling, name); };
  if (t.variables.empty())
    throw std::invalid_argument("at least one " + flag("var") + " is needed");
  if (t.objectives.empty()) throw std::invalid_argument("an " + flag("objective") + " is needed");
  for (std::size_t i = 0; i < t.variables.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (t.variables[i].key == t.variables[j].key)
        throw std::invalid_argument(flag("var") + " " + t.variables[i].key + " is given twice (" +
                                    variable_text(t.variables[j]) + " and " +
                                    variable_text(t.variables[i]) + "); give each key once");
  if (t.objectives.size() > 1 && t.options.algorithm != Algorithm::nsga2)
    throw std::invalid_argument("several objectives need " + flag("algorithm") + " nsga2");
  if (t.objectives.size() < 2 && t.options.algorithm == Algorithm::nsga2)
    throw std::invalid_argument(("nsga2 needs at least two objectives (separated by ';' in " +
                                 flag("objective") + ", or " + flag("objective") +
                                 " repeated); for one objective use ga, pso, cmaes or de"));
  t.options.validate();
  const scenario::Scenario base = scenario::read_scenario(t.scenario_path);
  const scenario::ControllerSpec& start = tuned_controller(base, t.controller, t.options.spelling);
  for (const auto& v : t.variables) {
    if (v.key.rfind("input_scale.", 0) == 0) {
      const std::string idx = v.key.substr(12);
      const std::vector<double>* scale = scenario::input_scale(start);
      if (!scale)
        throw std::invalid_argument(flag("var") + " " + v.key + ": a " +
                                    scenario::kind_name(start.kind()) +
                                    " controller has no input_scale");
      const std::size_t n = scale->size();
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos ||
          idx.size() > 9 || std::stoul(idx) >= n)
        throw std::invalid_argument(flag("var") + " " + v.key + ": input_scale has " +
                                    std::to_string(n) + " elements (0 ... " +
                                    std::to_string(n - 1) + ")");
    }
  }
  // every bound must give a valid scenario: read it at the low and at the high corner
  for (const bool high : {false, true}) {
    std::vector<double> x;
    for (const auto& v : t.variables)
      x.push_back(high ? v.hi : v.lo);
    try {
      (void)scenario::read_scenario(t.scenario_path, overrides_for(t, base, x));
    } catch (const scenario::ScenarioError& e) {
      throw std::invalid_argument(std::string(flag("var") + " bounds: at the ") +
                                  (high ? "high" : "low") + " bounds: " + e.what());
    }
  }
  TuneResult r;
  const std::shared_ptr<const analysis::Placement> frontier = frontier_if_needed(t, base);
  // the starting point must give every objective a value: a tune of inf or NaN tunes nothing
  r.start_metrics = run_metrics(base, start, frontier.get());
  for (const auto& o : t.objectives)
    if (const double v = o.evaluate(r.start_metrics); !std::isfinite(v))
      throw std::invalid_argument("objective '" + o.text() + "' is " + exact(v) +
                                  " at the starting point (controller '" + t.controller + "' as " +
                                  t.scenario_path +
                                  " gives it); an objective must be a finite number there");
  Problem p;
  for (const auto& v : t.variables) {
    p.lo.push_back(v.lo);
    p.hi.push_back(v.hi);
  }
  p.objectives = t.objectives.size();
  p.recorded = 1 + t.constraints.size();  // run_ok, violation_K
  const TuneSpec spec = t;
  p.fitness = [spec, base, frontier](const std::vector<double>& x) {
    const std::size_t m = spec.objectives.size();
    std::vector<double> f(m, 1e12);  // a run that fails
    f.push_back(0);                  // run_ok
    f.resize(m + 1 + spec.constraints.size(), std::numeric_limits<double>::quiet_NaN());
    try {
      const scenario::Scenario s =
          scenario::read_scenario(spec.scenario_path, overrides_for(spec, base, x));
      const auto metrics = run_metrics(
          s, tuned_controller(s, spec.controller, spec.options.spelling), frontier.get());
      double penalty = 0;
      for (std::size_t k = 0; k < spec.constraints.size(); ++k) {
        const Constraint& c = spec.constraints[k];
        const auto found = metrics.find(c.metric);
        const double v =
            found == metrics.end() ? std::numeric_limits<double>::quiet_NaN() : found->second;
        const double violation = c.at_least ? c.bound - v : v - c.bound;
        if (violation > 0 || std::isnan(v)) penalty += 1e6 + 1e3 * (std::isnan(v) ? 1 : violation);
        f[m + 1 + k] = std::isnan(v) ? v : std::max(0.0, violation);
      }
      for (std::size_t k = 0; k < m; ++k) {
        const double o = spec.objectives[k].evaluate(metrics);
        f[k] = (std::isfinite(o) ? o : 1e12) + penalty;
      }
      f[m] = 1;
    } catch (const sim::SimulationError&) {
    } catch (const scenario::ScenarioError&) {
    } catch (const fuzzy::FisError&) {
    } catch (const std::invalid_argument&) {
    }
    return f;
  };
  if (hooks.started) hooks.started();
  Hooks h;
  h.progress = hooks.progress;
  h.replay = hooks.replay;
  h.checkpoint = hooks.checkpoint;
  h.peers = hooks.peers;
  r.optimum = optimise(p, t.options, h);
  r.best = overrides_for(t, base, r.optimum.x);
  const scenario::Scenario best = scenario::read_scenario(t.scenario_path, r.best);
  r.best_metrics =
      run_metrics(best, tuned_controller(best, t.controller, t.options.spelling), frontier.get());
  for (const auto& c : t.constraints) {
    const auto found = r.best_metrics.find(c.metric);
    const double v =
        found == r.best_metrics.end() ? std::numeric_limits<double>::quiet_NaN() : found->second;
    const double by = c.at_least ? c.bound - v : v - c.bound;
    if (by > 0 || std::isnan(v)) r.violations.push_back({c.text, c.metric, v, by});
  }
  const std::size_t m = t.objectives.size();
  for (const auto& e : r.optimum.log)
    if (e.f[m] == 1 && std::all_of(e.f.begin() + static_cast<std::ptrdiff_t>(m) + 1, e.f.end(),
                                   [](double v) { return v == 0; }))
      ++r.feasible_points;
  return r;
}

}  // namespace ridelab::tune
