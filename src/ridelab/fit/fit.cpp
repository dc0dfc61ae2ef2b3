#include "ridelab/fit/fit.hpp"

#include "ridelab/evaluation/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/scenario/input_scale_edit.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"
#include "ridelab/tune/optimise.hpp"
#include "ridelab/tune/tune.hpp"

namespace ridelab::fit {
namespace {

constexpr const auto& kSignals = evaluation::kTable2Signals;
constexpr double kFailed = 1e6;  // the objective of a run that fails

std::string paper_stat(const std::string& stat) {
  return stat == "reduction" ? "reduction_percent" : stat;
}

// Table 2's three signals of one run, read as the scenario's [metrics] table2_* say (the fit's
// measure.* keys become those): the evaluation's peaks.
std::array<metrics::Peaks, 3> read_peaks(const scenario::Scenario& s,
                                         const scenario::ControllerSpec& c) {
  thread_local evaluation::Evaluation ev;  // its trace's storage reused
  evaluation::evaluate_into(ev, s, c);
  return ev.peaks;
}

double to_searched(const Parameter& p, double v) {
  return p.log ? std::log10(v) : v;
}
double from_searched(const Parameter& p, double u) {
  return p.log ? std::pow(10.0, u) : u;
}

bool is_measure(const std::string& key) {
  return key.rfind("measure.", 0) == 0;
}

// measure.record_step_s and measure.acceleration: the [metrics] keys of the reading
scenario::Override edit_of(const std::string& key, const std::string& value) {
  if (key == "measure.record_step_s") return {"metrics.table2_record_step_s", value};
  if (key == "measure.acceleration") {
    const bool quoted = value.size() >= 2 && value.front() == '"' && value.back() == '"';
    return {"metrics.table2_acceleration", quoted ? value : "\"" + value + "\""};
  }
  if (is_measure(key))
    throw std::invalid_argument(key +
                                ": no such setting; expected measure.record_step_s or "
                                "measure.acceleration");
  return {key, value};
}

std::vector<scenario::Override> edits_of(const Alternative& alt, const std::vector<Parameter>& ps,
                                         const std::vector<double>& x,
                                         const scenario::Scenario* base = nullptr) {
  std::vector<scenario::Override> edits;
  // "controllers.NAME.input_scale.N": element N of that controller's input_scale (the base
  // file's array with the element replaced, every element edit of one array in one edit)
  scenario::InputScaleEdits arrays;
  const auto put = [&](const std::string& key, const std::string& value) {
    const auto el = scenario::InputScaleEdits::element_of(key);
    if (!el) {
      edits.push_back(edit_of(key, value));
      return;
    }
    const scenario::ControllerSpec* c =
        base ? scenario::find_controller(*base, el->controller) : nullptr;
    const std::vector<double>* given = c ? scenario::input_scale(*c) : nullptr;
    if (!given)
      throw std::invalid_argument(key + ": controller '" + el->controller + "' has no input_scale");
    double v = 0;
    if (!parse_finite(value, v) || !arrays.set(*c, el->index, v))
      throw std::invalid_argument(key + ": input_scale has " + std::to_string(given->size()) +
                                  " elements; the value must be a number");
  };
  for (const auto& [k, v] : alt.set)
    put(k, v);
  for (std::size_t i = 0; i < ps.size(); ++i)
    put(ps[i].key, shortest_number(x[i]));
  for (auto& o : arrays.overrides())
    edits.push_back(std::move(o));
  return edits;
}

}  // namespace

std::string Cell::name() const {
  return std::string(kSignals[signal]) + "." + stat;
}

Cell parse_cell(const std::string& text) {
  const auto dot = text.find('.');
  const std::string sig = trim_blanks(text.substr(0, dot));
  const std::string stat = dot == std::string::npos ? "" : trim_blanks(text.substr(dot + 1));
  for (int k = 0; k < 3; ++k)
    if (sig == kSignals[k] &&
        (stat == "max" || stat == "min" || stat == "width" || stat == "reduction"))
      return {k, stat};
  throw std::invalid_argument("'" + text +
                              "' is not a cell; expected SIGNAL.STAT with SIGNAL deflection, "
                              "velocity or acceleration and STAT max, min, width or reduction");
}

std::vector<Cell> parse_cells(const std::string& text, bool reductions) {
  std::vector<Cell> cells;
  if (trim_blanks(text) == "all") {
    for (int k = 0; k < 3; ++k)
      for (const char* stat : {"max", "min", "width"})
        cells.push_back({k, stat});
    if (reductions)
      for (int k = 0; k < 3; ++k)
        cells.push_back({k, "reduction"});
    return cells;
  }
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    if (!trim_blanks(item).empty()) cells.push_back(parse_cell(item));
    at = comma + 1;
  }
  return cells;
}

std::map<std::string, double> cells_of(const scenario::Scenario& s, const std::string& system) {
  const auto p = read_peaks(s, scenario::controller_named(s, system));
  std::map<std::string, double> out;
  for (int k = 0; k < 3; ++k) {
    out[std::string(kSignals[k]) + ".max"] = p[k].max;
    out[std::string(kSignals[k]) + ".min"] = p[k].min;
    out[std::string(kSignals[k]) + ".width"] = p[k].width;
  }
  if (system != "passive")
    if (const scenario::ControllerSpec* base = scenario::find_controller(s, "passive")) {
      const auto red = report::reductions(read_peaks(s, *base), p);
      for (int k = 0; k < 3; ++k)
        out[std::string(kSignals[k]) + ".reduction"] = red[k];
    }
  return out;
}

Parameter parse_parameter(const std::string& text, const Spelling& spelling) {
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(flag("var") + " '" + text + "': " + why +
                                "; expected KEY=LO:HI or KEY=LO:HI:log");
  };
  const tune::VariableText parts = tune::split_variable(text, true);
  if (!parts.has_equals || text.front() == '=') fail("no KEY=");
  Parameter p;
  p.key = parts.key;
  p.log = parts.log;
  if (!parts.has_colon) fail("no LO:HI");
  if (!parse_finite(parts.lo, p.lo) || !parse_finite(parts.hi, p.hi))
    fail("LO and HI must be numbers");
  if (!(p.lo < p.hi)) fail("LO must be below HI");
  if (p.log && !(p.lo > 0)) fail("a log scale needs LO > 0");
  return p;
}

Alternative parse_alternative(const std::string& text, const Spelling& spelling) {
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  Alternative a;
  const auto colon = text.find(':');
  a.name = trim_blanks(text.substr(0, colon));
  if (a.name.empty())
    throw std::invalid_argument(flag("alternative") + " '" + text +
                                "': expected NAME or NAME:KEY=VALUE;KEY=VALUE");
  if (colon == std::string::npos) return a;
  const std::string rest = text.substr(colon + 1);
  std::size_t at = 0;
  while (at <= rest.size()) {
    const std::size_t semi = std::min(rest.find(';', at), rest.size());
    const std::string item = rest.substr(at, semi - at);
    at = semi + 1;
    if (trim_blanks(item).empty()) continue;
    const auto tilde = item.find('~');
    const auto eq = item.find('=');
    if (tilde != std::string::npos && (eq == std::string::npos || tilde < eq)) {
      std::string as_var = item;
      as_var[tilde] = '=';
      a.parameters.push_back(parse_parameter(trim_blanks(as_var), spelling));
      continue;
    }
    if (eq == std::string::npos || trim_blanks(item.substr(0, eq)).empty())
      throw std::invalid_argument(flag("alternative") + " '" + text + "': '" + item +
                                  "' is not KEY=VALUE or KEY~LO:HI[:log]");
    a.set.emplace_back(trim_blanks(item.substr(0, eq)), trim_blanks(item.substr(eq + 1)));
  }
  return a;
}

std::vector<scenario::Override> overrides_of(const FitSpec& spec, const AlternativeResult& a) {
  const scenario::Scenario base = scenario::read_scenario(spec.scenario_path);
  return edits_of(Alternative{a.name, a.set, {}}, a.parameters, a.x, &base);
}

std::vector<std::string> input_files(const FitSpec& spec) {
  const scenario::Scenario base = scenario::read_scenario(spec.scenario_path);
  std::vector<std::string> files = scenario::input_files(base);
  for (const Alternative& alt : spec.alternatives) {
    try {
      const scenario::Scenario s = scenario::read_scenario(
          spec.scenario_path, edits_of(Alternative{alt.name, alt.set, {}}, {}, {}, &base));
      for (auto& f : scenario::input_files(s))
        if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(std::move(f));
    } catch (const std::exception&) {  // run_fit says what is wrong with it
    }
  }
  return files;
}

FitResult run_fit(const FitSpec& spec, const FitProgress& progress) {
  const auto flag = [&](const char* name) { return spell(spec.spelling, name); };
  if (spec.fit.empty()) throw std::invalid_argument(flag("fit") + ": at least one cell to fit");
  if (spec.seeds < 1 || spec.seeds > 100)
    throw std::invalid_argument(flag("seeds") + ": 1 ... 100");
  const scenario::Scenario base = scenario::read_scenario(spec.scenario_path);
  try {
    (void)scenario::controller_named(base, spec.system);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag("system") + " " + spec.system + ": " + e.what());
  }
  std::map<std::string, double> target;
  for (const auto* list : {&spec.fit, &spec.predict})
    for (const Cell& c : *list) {
      if (c.stat == "reduction" &&
          (spec.system == "passive" || !scenario::find_controller(base, "passive")))
        throw std::invalid_argument(c.name() +
                                    ": a reduction needs a controller named 'passive' in the "
                                    "scenario, and another system");
      if (const auto it = spec.targets.find(c.name()); it != spec.targets.end())
        target[c.name()] = it->second;
      else if (const auto v = report::published_value(spec.system, c.signal, paper_stat(c.stat)))
        target[c.name()] = *v;
      else
        throw std::invalid_argument(c.name() + ": the paper has no such cell for '" + spec.system +
                                    ("'; give its target (" + flag("target") + " CELL=VALUE)"));
      if (target[c.name()] == 0)
        throw std::invalid_argument(c.name() + ": a target of 0 has no relative residual");
    }
  for (const Cell& c : spec.fit)
    for (const Cell& d : spec.predict)
      if (c == d)
        throw std::invalid_argument(c.name() +
                                    " is both fitted and predicted: a prediction must be a cell "
                                    "the fit did not see");
  std::vector<Alternative> alts = spec.alternatives;
  if (alts.empty()) alts.push_back({"as stated", {}, {}});
  for (const auto& alt : alts)
    for (const auto* list : {&spec.parameters, &alt.parameters})
      for (const auto& p : *list)
        if (!is_measure(p.key) && p.key.find('.') == std::string::npos)
          throw std::invalid_argument("parameter " + p.key +
                                      ": expected a scenario key (controllers.pid.kp, "
                                      "road.duration_s, ...) or measure.record_step_s");
  const double rate = base.sim.controller_rate_hz;
  FitResult result;
  result.fitted_cells = spec.fit.size();
  const auto evaluate = [&](const Alternative& alt, const std::vector<Parameter>& ps,
                            const std::vector<double>& x, bool all,
                            std::vector<CellResult>* cells) -> double {
    const scenario::Scenario s =
        scenario::read_scenario(spec.scenario_path, edits_of(alt, ps, x, &base));
    const auto values = cells_of(s, spec.system);
    double sum = 0;
    for (const Cell& c : spec.fit) {
      const double t = target.at(c.name()), v = values.at(c.name());
      const double r = (v - t) / std::fabs(t);
      sum += r * r;
      if (cells) cells->push_back({c, t, v, r, true});
    }
    if (all && cells)
      for (const Cell& c : spec.predict) {
        const double t = target.at(c.name()), v = values.at(c.name());
        cells->push_back({c, t, v, (v - t) / std::fabs(t), false});
      }
    return std::sqrt(sum / static_cast<double>(spec.fit.size()));
  };
  for (std::size_t ai = 0; ai < alts.size(); ++ai) {
    const Alternative& alt = alts[ai];
    AlternativeResult r;
    r.name = alt.name;
    r.set = alt.set;
    r.parameters = spec.parameters;
    r.parameters.insert(r.parameters.end(), alt.parameters.begin(), alt.parameters.end());
    const std::vector<Parameter>& ps = r.parameters;
    const Alternative edits{alt.name, alt.set, {}};
    // both corners must make a valid scenario and measure: an error now, not a penalty later
    for (const bool high : {false, true}) {
      std::vector<double> x;
      for (const auto& p : ps)
        x.push_back(high ? p.hi : p.lo);
      try {
        (void)scenario::read_scenario(spec.scenario_path, edits_of(edits, ps, x, &base));
      } catch (const scenario::ScenarioError& e) {
        throw std::invalid_argument("alternative '" + alt.name + "' at the " +
                                    (high ? "high" : "low") + " bounds: " + e.what());
      }
    }
    if (ps.empty()) {
      if (progress) progress(ai, 0);
      r.seed_objective.push_back(0);
      ++r.runs;
    } else {
      tune::Problem prob;
      for (const auto& p : ps) {
        prob.lo.push_back(to_searched(p, p.lo));
        prob.hi.push_back(to_searched(p, p.hi));
      }
      prob.fitness = [&](const std::vector<double>& u) {
        std::vector<double> x(u.size());
        for (std::size_t i = 0; i < u.size(); ++i)
          x[i] = from_searched(ps[i], u[i]);
        try {
          return std::vector<double>{evaluate(edits, ps, x, false, nullptr)};
        } catch (const std::exception&) {
          return std::vector<double>{kFailed};
        }
      };
      double best = std::numeric_limits<double>::infinity();
      for (unsigned seed = 1; seed <= spec.seeds; ++seed) {
        if (progress) progress(ai, seed);
        tune::Options o;
        o.algorithm = tune::Algorithm::pso;
        o.generations = spec.generations;
        o.population = spec.population;
        o.seed = seed;
        o.threads = 1;
        o.spelling = spec.spelling;
        const tune::Optimum opt = tune::optimise(prob, o);
        std::vector<double> x(opt.x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
          x[i] = from_searched(ps[i], opt.x[i]);
          if (ps[i].key == "measure.record_step_s")  // what was used: whole periods
            x[i] = static_cast<double>(metrics::recorded_every({x[i], "exact"}, rate)) / rate;
        }
        r.seeds.push_back(x);
        r.seed_objective.push_back(opt.f[0]);
        r.runs += opt.evaluations;
        if (opt.f[0] < best) {
          best = opt.f[0];
          r.x = x;
        }
      }
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const Parameter& p = ps[i];
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& x : r.seeds) {
          lo = std::min(lo, to_searched(p, x[i]));
          hi = std::max(hi, to_searched(p, x[i]));
        }
        r.spread = std::max(r.spread, (hi - lo) / (to_searched(p, p.hi) - to_searched(p, p.lo)));
      }
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const double lo = to_searched(ps[i], ps[i].lo), hi = to_searched(ps[i], ps[i].hi);
        const double u = to_searched(ps[i], r.x[i]);
        if (u - lo < 1e-3 * (hi - lo) || hi - u < 1e-3 * (hi - lo)) r.at_bound.push_back(ps[i].key);
      }
      const auto [omin, omax] =
          std::minmax_element(r.seed_objective.begin(), r.seed_objective.end());
      // agreeing seeds: the same parameters (1 % of each range) and the same residual (within
      // 1 % of it, or 0.1 percentage points when the fit is that close)
      r.unique = r.spread < 0.01 && *omax - *omin <= std::max(0.01 * *omin, 1e-3);
    }
    try {
      r.fit_rms = evaluate(edits, ps, r.x, true, &r.cells);
      double sum = 0;
      std::size_t n = 0;
      for (const auto& c : r.cells)
        if (!c.fitted) {
          sum += c.residual * c.residual;
          ++n;
        }
      r.predict_rms = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    } catch (const std::exception& e) {
      r.failure = e.what();
      r.fit_rms = r.predict_rms = kFailed;
    }
    result.alternatives.push_back(std::move(r));
  }
  // the best explanation accounts for the most: the lowest rms over the fitted and the predicted
  // cells together (on a tie, the fewest edits and parameters)
  const auto overall = [&](const AlternativeResult& a) {
    const double nf = static_cast<double>(spec.fit.size()),
                 np = static_cast<double>(spec.predict.size());
    return std::sqrt((a.fit_rms * a.fit_rms * nf + a.predict_rms * a.predict_rms * np) / (nf + np));
  };
  for (std::size_t i = 1; i < result.alternatives.size(); ++i) {
    const auto& a = result.alternatives[i];
    const auto& b = result.alternatives[result.best];
    const double oa = overall(a), ob = overall(b);
    if (oa < ob * (1 - 1e-9) || (oa <= ob * (1 + 1e-9) && a.set.size() + a.parameters.size() <
                                                              b.set.size() + b.parameters.size()))
      result.best = i;
  }
  for (auto& a : result.alternatives)
    a.overall_rms = overall(a);
  return result;
}

}  // namespace ridelab::fit
