#include "ridelab/tune/tune.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"

namespace ridelab::tune {
namespace {

const std::map<std::string, std::string>& aliases() {
  static const std::map<std::string, std::string> a = {{"aw", "iso2631_aw_m_s2"},
                                                       {"vdv", "vdv_m_s1_75"},
                                                       {"rms_accel", "body_accel_rms_m_s2"},
                                                       {"peak_accel", "body_accel_peak_m_s2"},
                                                       {"travel_peak", "travel_peak_m"},
                                                       {"travel_rms", "travel_rms_m"},
                                                       {"tyre_rms", "tyre_load_rms_fraction"},
                                                       {"force_peak", "force_peak_N"},
                                                       {"force_rms", "force_rms_N"}};
  return a;
}

std::string canonical(const std::string& name) {
  const auto it = aliases().find(name);
  return it == aliases().end() ? name : it->second;
}

bool known_metric(const std::string& name) {
  const auto names = metric_names();
  return std::find(names.begin(), names.end(), canonical(name)) != names.end();
}

std::string names_list() {
  std::string s;
  for (const auto& n : metric_names())
    s += (s.empty() ? "" : ", ") + n;
  for (const auto& [a, n] : aliases())
    s += ", " + a;
  return s;
}

double parse_number(const std::string& s, const std::string& what) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}

// The overrides for a decision vector. input_scale.K edits one element of the array.
std::vector<scenario::Override> overrides_for(const TuneSpec& t, const scenario::Scenario& base,
                                              const std::vector<double>& x) {
  std::vector<scenario::Override> ov;
  const scenario::ControllerSpec* c = nullptr;
  for (const auto& cs : base.controllers)
    if (cs.name == t.controller) c = &cs;
  std::vector<double> in_scale = c ? c->mapping.input_scale : std::vector<double>{};
  if (c && c->kind == scenario::ControllerKind::fuzzy_pid) in_scale = c->schedule.input_scale;
  bool scale_changed = false;
  for (std::size_t i = 0; i < t.variables.size(); ++i) {
    const std::string& k = t.variables[i].key;
    if (k.rfind("input_scale.", 0) == 0) {
      const std::size_t idx = std::stoul(k.substr(12));
      in_scale.at(idx) = x[i];
      scale_changed = true;
      continue;
    }
    ov.push_back({"controllers." + t.controller + "." + k, fuzzy::format_number(x[i])});
  }
  if (scale_changed) {
    std::string arr = "[";
    for (std::size_t i = 0; i < in_scale.size(); ++i)
      arr += (i ? ", " : "") + fuzzy::format_number(in_scale[i]);
    ov.push_back({"controllers." + t.controller + ".input_scale", arr + "]"});
  }
  return ov;
}

std::string variable_text(const Variable& v) {
  return v.key + "=" + fuzzy::format_number(v.lo) + ":" + fuzzy::format_number(v.hi);
}

// A number as a message shows it; NaN as "nan" whatever its sign.
std::string exact(double v) {
  return std::isnan(v) ? "nan" : fuzzy::format_number(v);
}

const scenario::ControllerSpec& find_controller(const scenario::Scenario& s,
                                                const std::string& name) {
  for (const auto& c : s.controllers)
    if (c.name == name) return c;
  std::string names;
  for (const auto& c : s.controllers)
    names += (names.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("--controller: no controller '" + name + "' in " + s.path +
                              "; it has " + names);
}

}  // namespace

Variable parse_variable(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw std::invalid_argument("--var '" + text + "': expected KEY=LO:HI");
  Variable v;
  v.key = trim_blanks(text.substr(0, eq));
  if (v.key.empty()) throw std::invalid_argument("--var '" + text + "': the key is empty");
  v.lo = parse_number(trim_blanks(text.substr(eq + 1, colon - eq - 1)),
                      "--var " + v.key + " low bound");
  v.hi = parse_number(trim_blanks(text.substr(colon + 1)), "--var " + v.key + " high bound");
  if (!(v.lo < v.hi))
    throw std::invalid_argument("--var " + v.key + ": the low bound must be below the high one");
  return v;
}

std::vector<std::string> metric_names() {
  std::vector<std::string> n = {"deflection_width_m", "velocity_width_m_s",
                                "acceleration_width_m_s2"};
  for (const auto& [name, v] : metrics::named_values(metrics::RideMetrics{}))
    n.push_back(name);
  return n;
}

Expression::Expression(const std::string& text) : text_(text) {
  // evaluation recurses once per operator: a bound keeps a pasted blob from the stack's end
  if (text_.size() > kMaxExpressionLength)
    throw std::invalid_argument("objective " + excerpt(text_) + ": longer than " +
                                std::to_string(kMaxExpressionLength) + " characters");
  root_ = parse_sum();
  while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
    ++pos_;
  if (pos_ != text_.size())
    throw std::invalid_argument("objective '" + text_ + "': unexpected '" + text_.substr(pos_) +
                                "' at position " + std::to_string(pos_ + 1));
}

int Expression::parse_sum() {
  int a = parse_product();
  for (;;) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-')) return a;
    const char op = text_[pos_++];
    const int b = parse_product();
    nodes_.push_back({op, 0, "", a, b});
    a = static_cast<int>(nodes_.size()) - 1;
  }
}

int Expression::parse_product() {
  int a = parse_factor();
  for (;;) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/')) return a;
    const char op = text_[pos_++];
    const int b = parse_factor();
    nodes_.push_back({op, 0, "", a, b});
    a = static_cast<int>(nodes_.size()) - 1;
  }
}

int Expression::parse_factor() {
  while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
    ++pos_;
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("objective '" + text_ + "': " + what + " at position " +
                                std::to_string(pos_ + 1));
  };
  if (pos_ >= text_.size()) fail("expected a metric, a number or '('");
  const char c = text_[pos_];
  if (c == '(') {
    ++pos_;
    const int a = parse_sum();
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || text_[pos_] != ')') fail("expected ')'");
    ++pos_;
    return a;
  }
  if (c == '-') {
    ++pos_;
    const int a = parse_factor();
    nodes_.push_back({'u', 0, "", a, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
    double v = 0;
    const auto r = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), v);
    if (r.ec != std::errc()) fail("bad number");
    pos_ = static_cast<std::size_t>(r.ptr - text_.data());
    nodes_.push_back({'n', v, "", -1, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
    const std::size_t b = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    const std::string name = text_.substr(b, pos_ - b);
    if (!known_metric(name))
      throw std::invalid_argument("objective '" + text_ + "': unknown metric '" + name +
                                  "'; expected one of " + names_list());
    nodes_.push_back({'v', 0, canonical(name), -1, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  fail(std::string("unexpected '") + c + "'");
  return -1;
}

double Expression::eval(int i, const std::map<std::string, double>& m) const {
  const Node& n = nodes_[static_cast<std::size_t>(i)];
  switch (n.op) {
    case 'n':
      return n.value;
    case 'v': {
      const auto it = m.find(n.name);
      return it == m.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    }
    case 'u':
      return -eval(n.a, m);
    case '+':
      return eval(n.a, m) + eval(n.b, m);
    case '-':
      return eval(n.a, m) - eval(n.b, m);
    case '*':
      return eval(n.a, m) * eval(n.b, m);
    case '/':
      return eval(n.a, m) / eval(n.b, m);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Expression::evaluate(const std::map<std::string, double>& m) const {
  return eval(root_, m);
}

Constraint parse_constraint(const std::string& text) {
  Constraint c;
  c.text = text;
  auto at = text.find(">=");
  c.at_least = true;
  if (at == std::string::npos) {
    at = text.find("<=");
    c.at_least = false;
  }
  if (at == std::string::npos)
    throw std::invalid_argument("--constraint '" + text + "': expected NAME>=VALUE or NAME<=VALUE");
  c.metric = canonical(trim_blanks(text.substr(0, at)));
  if (!known_metric(c.metric))
    throw std::invalid_argument("--constraint '" + text + "': unknown metric '" + c.metric +
                                "'; expected one of " + names_list());
  c.bound = parse_number(trim_blanks(text.substr(at + 2)), "--constraint " + c.metric);
  return c;
}

std::map<std::string, double> run_metrics(const scenario::Scenario& s,
                                          const scenario::ControllerSpec& c) {
  thread_local sim::Trace trace;
  auto ctl = scenario::make_controller(c);
  sim::simulate_into(trace, s.vehicle, s.road, *ctl, s.actuator, s.sim);
  std::map<std::string, double> m;
  m["deflection_width_m"] = metrics::peaks(trace.deflection_m).width;
  m["velocity_width_m_s"] = metrics::peaks(trace.velocity_m_per_s).width;
  m["acceleration_width_m_s2"] = metrics::peaks(trace.acceleration_m_per_s2).width;
  for (const auto& [name, v] :
       metrics::named_values(metrics::ride_metrics(trace, s.vehicle, s.metrics)))
    m[name] = v;
  return m;
}

TuneResult run_tune(const TuneSpec& t, const std::function<void(const Progress&)>& progress) {
  if (t.variables.empty()) throw std::invalid_argument("at least one --var is needed");
  if (t.objectives.empty()) throw std::invalid_argument("an --objective is needed");
  for (std::size_t i = 0; i < t.variables.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (t.variables[i].key == t.variables[j].key)
        throw std::invalid_argument("--var " + t.variables[i].key + " is given twice (" +
                                    variable_text(t.variables[j]) + " and " +
                                    variable_text(t.variables[i]) + "); give each key once");
  if (t.objectives.size() > 1 && t.options.algorithm != Algorithm::nsga2)
    throw std::invalid_argument("several objectives need --algorithm nsga2");
  if (t.objectives.size() < 2 && t.options.algorithm == Algorithm::nsga2)
    throw std::invalid_argument(
        "nsga2 needs at least two objectives (separated by ';' in --objective, or --objective "
        "repeated); for one objective use ga, pso, cmaes or de");
  t.options.validate();
  const scenario::Scenario base = scenario::read_scenario(t.scenario_path);
  const scenario::ControllerSpec& start = find_controller(base, t.controller);
  for (const auto& v : t.variables) {
    if (v.key.rfind("input_scale.", 0) == 0) {
      const std::string idx = v.key.substr(12);
      const std::size_t n = start.kind == scenario::ControllerKind::fuzzy_pid
                                ? start.schedule.input_scale.size()
                                : start.mapping.input_scale.size();
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos ||
          idx.size() > 9 || std::stoul(idx) >= n)
        throw std::invalid_argument("--var " + v.key + ": input_scale has " + std::to_string(n) +
                                    " elements (0 ... " + std::to_string(n - 1) + ")");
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
      throw std::invalid_argument(std::string("--var bounds: at the ") + (high ? "high" : "low") +
                                  " bounds: " + e.what());
    }
  }
  TuneResult r;
  // the starting point must give every objective a value: a tune of inf or NaN tunes nothing
  r.start_metrics = run_metrics(base, start);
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
  const TuneSpec spec = t;
  p.fitness = [spec, base](const std::vector<double>& x) {
    std::vector<double> f(spec.objectives.size(), 1e12);  // a run that fails
    try {
      const scenario::Scenario s =
          scenario::read_scenario(spec.scenario_path, overrides_for(spec, base, x));
      const auto m = run_metrics(s, find_controller(s, spec.controller));
      double penalty = 0;
      for (const auto& c : spec.constraints) {
        const double v = m.at(c.metric);
        const double violation = c.at_least ? c.bound - v : v - c.bound;
        if (violation > 0 || std::isnan(v)) penalty += 1e6 + 1e3 * (std::isnan(v) ? 1 : violation);
      }
      for (std::size_t k = 0; k < f.size(); ++k) {
        const double o = spec.objectives[k].evaluate(m);
        f[k] = (std::isfinite(o) ? o : 1e12) + penalty;
      }
    } catch (const sim::SimulationError&) {
    } catch (const scenario::ScenarioError&) {
    } catch (const fuzzy::FisError&) {
    } catch (const std::invalid_argument&) {
    }
    return f;
  };
  r.optimum = optimise(p, t.options, progress);
  r.best = overrides_for(t, base, r.optimum.x);
  const scenario::Scenario best = scenario::read_scenario(t.scenario_path, r.best);
  r.best_metrics = run_metrics(best, find_controller(best, t.controller));
  return r;
}

void write_tune_results(const TuneSpec& t, const TuneResult& r, const std::string& folder) {
  namespace fs = std::filesystem;
  const std::string& tmp = folder;
  const std::string& dir = folder;
  {
    auto write = [&](const std::string& name, const std::string& text) {
      std::ofstream f(fs::path(tmp) / name, std::ios::binary);
      f << text;
      if (!f.flush()) throw std::runtime_error(dir + "/" + name + ": cannot write");
    };
    std::string header = "# ridelab tune: " + t.controller + " in " + t.scenario_path + ", " +
                         to_string(t.options.algorithm) + ", " +
                         std::to_string(t.options.generations) + " generations x " +
                         std::to_string(t.options.population) + " x " +
                         std::to_string(r.optimum.islands) + " islands, seed " +
                         std::to_string(t.options.seed) + "\n# objective:";
    for (const auto& o : t.objectives)
      header += " " + o.text() + ";";
    header += "\n# tuned:";
    for (const auto& o : r.best)
      header += " " + o.key + " = " + o.value + ";";
    // a name and an output folder of its own, so that running it does not overwrite the original
    const std::string tuned_name =
        scenario::read_scenario(t.scenario_path).name + "-tuned-" + t.controller;
    auto with_name = r.best;
    with_name.push_back({"name", "\"" + tuned_name + "\""});
    with_name.push_back({"output.dir", "\"out/" + tuned_name + "\""});
    write("best.toml", header + "\n" + scenario::scenario_text(t.scenario_path, with_name));
    std::string h = "generation,best,mean\n";
    for (const auto& row : r.optimum.history)
      h += std::to_string(row.generation) + "," + report::csv_number(row.best) + "," +
           report::csv_number(row.mean) + "\n";
    write("history.csv", h);
    if (!r.optimum.pareto.empty()) {
      std::string pc;
      for (const auto& v : t.variables)
        pc += v.key + ",";
      for (std::size_t k = 0; k < t.objectives.size(); ++k)
        pc += "objective_" + std::to_string(k + 1) + (k + 1 < t.objectives.size() ? "," : "\n");
      for (const auto& [x, f] : r.optimum.pareto) {
        std::string row;
        for (double v : x)
          row += report::csv_number(v) + ",";
        for (std::size_t k = 0; k < f.size(); ++k)
          row += report::csv_number(f[k]) + (k + 1 < f.size() ? "," : "\n");
        pc += row;
      }
      write("pareto.csv", pc);
    }
    // the tuned scenario's controllers on three roads
    const std::string best_path = (fs::path(tmp) / "best.toml").string();
    const scenario::Scenario best = scenario::read_scenario(best_path);
    struct RoadCase {
      std::string name;
      road::Profile road;
      double duration_s;
    };
    road::Iso8608Spec iso;
    iso.road_class = 'C';
    iso.seed = 20261213;  // not the tuning road of data/tune.toml (seed 8608): out of sample
    iso.length_m = 20.0 * 20 + 10;
    const std::vector<RoadCase> roads = {
        {"paper_step", road::Step{-0.1, 0}, 5.0},
        {"bump_0.1m", road::Bump{0.1, 2.0, 5.0, 10.0}, 5.0},
        {"iso_c_72kmh", road::Iso8608Road{20.0, std::make_shared<const road::Iso8608Profile>(iso)},
         20.0}};
    std::string c = "road,controller";
    const auto names = metric_names();
    for (const auto& n : names)
      c += "," + n;
    c += "\n";
    for (const auto& rc : roads) {
      scenario::Scenario s = best;
      s.road = rc.road;
      s.sim.duration_s = rc.duration_s;
      for (const auto& spec : s.controllers) {
        c += rc.name + "," + spec.name;
        try {
          const auto m = run_metrics(s, spec);
          for (const auto& n : names)
            c += "," + report::csv_number(m.at(n));
        } catch (const sim::SimulationError&) {
          for (std::size_t k = 0; k < names.size(); ++k)
            c += ",";
        }
        c += "\n";
      }
    }
    write("comparison.csv", c);
  }
}

}  // namespace ridelab::tune
