#include "ridelab/tune/tune.hpp"

#include "ridelab/model/half_car.hpp"
#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/model/vehicle.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/hash.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/input_scale_edit.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"
#include "ridelab/version.hpp"

namespace ridelab::tune {
namespace fs = std::filesystem;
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
  return it == aliases().end() ? evaluation::current_name(name) : it->second;
}

// Every metric some vehicle has (the catalog's: the quarter car's, and a half car's with cargo,
// its axles, pitch and cargo); a name the scenario's vehicle lacks evaluates to NaN (an
// infeasible point).
std::vector<std::string> every_metric_name() {
  std::vector<std::string> n;
  for (const auto& m : evaluation::full_catalog())
    n.push_back(m.name);
  for (const char* name : kFrontierMetrics)
    n.emplace_back(name);
  return n;
}

bool known_metric(const std::string& name) {
  static const auto names = every_metric_name();
  return std::find(names.begin(), names.end(), canonical(name)) != names.end();
}

std::string names_list() {
  std::string s;
  for (const auto& n : every_metric_name())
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

const scenario::ControllerSpec& tuned_controller(const scenario::Scenario& s,
                                                 const std::string& name) {
  if (const scenario::ControllerSpec* c = scenario::find_controller(s, name)) return *c;
  throw std::invalid_argument("--controller: no controller '" + name + "' in " + s.path +
                              "; it has " + scenario::controller_names(s));
}

std::string variable_text(const Variable& v) {
  return v.key + "=" + shortest_number(v.lo) + ":" + shortest_number(v.hi);
}

// ---- the checkpoint files (CheckpointFiles) ----

constexpr const char* kCheckpointFile = "checkpoint.toml";
constexpr const char* kHistoryHeader = "generation,best,mean\n";
// Every file a tune writes into its folder.
const std::set<std::string> kRunFiles = {
    report::kOutputMarker, "checkpoint.toml",      "evaluations.csv", "history.csv",
    "best.toml",           "best-infeasible.toml", "comparison.csv",  "pareto.csv"};

// ... and best_<controller>.fis (a FIS controller's tuned FIS in physical units).
bool is_run_file(const std::string& name) {
  return kRunFiles.count(name) ||
         (name.rfind("best_", 0) == 0 && name.size() > 9 &&
          name.substr(name.size() - 4) == ".fis" && name.find('/') == std::string::npos);
}

// The exact bits of x (a tie-break for sorting the log: 0 and -0).
std::string key_of(const std::vector<double>& x) {
  std::string k(x.size() * sizeof(double), '\0');
  if (!x.empty()) std::memcpy(k.data(), x.data(), k.size());
  return k;
}

std::string evaluations_header(const TuneSpec& t) {
  std::string h = "generation";
  for (const auto& v : t.variables)
    h += "," + v.key;
  for (std::size_t k = 1; k <= t.objectives.size(); ++k)
    h += ",objective_" + std::to_string(k);
  h += ",run_ok";
  for (std::size_t k = 1; k <= t.constraints.size(); ++k)
    h += ",violation_" + std::to_string(k);
  return h + "\n";
}

// A number in its shortest exact form (read back, it gives the same bits); NaN as "nan".
std::string exact(double v) {
  return std::isnan(v) ? "nan" : shortest_number(v);
}

std::string evaluation_row(const Evaluation& e) {
  std::string row = std::to_string(e.generation);
  for (double v : e.x)
    row += "," + exact(v);
  for (double v : e.f)
    row += "," + exact(v);
  return row + "\n";
}

bool parse_evaluation(const std::string& line, std::size_t nx, std::size_t nf, Evaluation& e) {
  const char* p = line.data();
  const char* end = p + line.size();
  const auto r = std::from_chars(p, end, e.generation);
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  for (std::size_t i = 0; i < nx + nf; ++i) {
    if (p == end || *p != ',') return false;
    double v = 0;
    const auto q = std::from_chars(p + 1, end, v);
    if (q.ec != std::errc()) return false;
    p = q.ptr;
    (i < nx ? e.x : e.f).push_back(v);
  }
  return p == end;
}

std::string history_row(const HistoryRow& row) {
  return std::to_string(row.generation) + "," + report::csv_number(row.best) + "," +
         report::csv_number(row.mean) + "\n";
}

// FNV-1a, 64 bits (from the legacy basis: hash.hpp), of a file's bytes ("" when it cannot be
// read).
std::string text_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  Fnv1a64 h(Fnv1a64::kLegacyBasis);
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
    h.mix(std::string_view(buf, static_cast<std::size_t>(in.gcount())));
  return h.text();
}

// What a checkpoint must match to be resumed by a command, field by field ([run]).
std::vector<std::pair<std::string, std::string>> identity(const TuneSpec& t) {
  std::string inputs;
  try {
    const auto files = scenario::input_files(scenario::read_scenario(t.scenario_path));
    for (std::size_t i = 1; i < files.size(); ++i)
      inputs += (inputs.empty() ? "" : " ") + text_hash(files[i]);
  } catch (const scenario::ScenarioError&) {
    inputs = "unreadable";
  }
  std::string vars, objectives, constraints;
  for (const auto& v : t.variables)
    vars += (vars.empty() ? "" : ", ") + variable_text(v);
  for (const auto& o : t.objectives)
    objectives += (objectives.empty() ? "" : "; ") + trim_blanks(o.text());
  for (const auto& c : t.constraints)
    constraints += (constraints.empty() ? "" : "; ") + c.metric + (c.at_least ? ">=" : "<=") +
                   shortest_number(c.bound);
  return {{"ridelab", kVersion},
          {"scenario_text", text_hash(t.scenario_path)},
          {"inputs_text", inputs},
          {"controller", t.controller},
          {"variables", vars},
          {"objectives", objectives},
          {"constraints", constraints},
          {"algorithm", to_string(t.options.algorithm)},
          {"population", std::to_string(t.options.population)},
          {"seed", std::to_string(t.options.seed)},
          {"islands", std::to_string(t.options.total_islands())},
          {"migrate_every", std::to_string(t.options.migrate_every)}};
}

}  // namespace

std::string identity_text(const TuneSpec& t) {
  std::string text;
  for (const auto& [field, value] : identity(t))
    text += field + "=" + value + "\n";
  return text;
}

namespace {

std::string field_label(const std::string& field) {
  if (field == "ridelab") return "ridelab version";
  if (field == "variables") return "--var set";
  if (field == "objectives") return "--objective";
  if (field == "constraints") return "--constraint set";
  if (field == "islands") return "number of islands (--threads, times the ranks)";
  if (field == "migrate_every") return "--migrate-every";
  return "--" + field;
}

std::string checkpoint_text(const TuneSpec& t, bool finished, unsigned done, std::size_t rows,
                            std::uintmax_t evaluations_bytes, std::uintmax_t history_bytes) {
  toml::table run;
  for (const auto& [field, value] : identity(t))
    run.insert(field, value);
  const auto i64 = [](auto v) { return static_cast<std::int64_t>(v); };
  toml::table root{{"finished", finished},
                   {"generations", i64(t.options.generations)},
                   {"generations_done", i64(done)},
                   {"evaluation_rows", i64(rows)},
                   {"evaluations_bytes", i64(evaluations_bytes)},
                   {"history_bytes", i64(history_bytes)},
                   {"run", std::move(run)}};
  std::ostringstream o;
  o << "# ridelab tune: the state of a run, which `ridelab tune ... --resume` continues from.\n"
       "# Written by ridelab; do not edit. --resume refuses it unless [run] matches the "
       "command.\n"
    << root << "\n";
  return o.str();
}

// Whole-file and append writes through the file descriptor, so that they can be synced.
void write_fd(int fd, const std::string& text, const fs::path& p, bool sync) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync) ::fsync(fd);
  ::close(fd);
}

void write_whole(const fs::path& p, const std::string& text, bool sync = false) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(errno));
  write_fd(fd, text, p, sync);
}

void append(const fs::path& p, const std::string& text) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(errno));
  write_fd(fd, text, p, true);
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

Variable parse_variable(const std::string& text) {
  const VariableText parts = split_variable(text, false);
  if (!parts.has_equals || !parts.has_colon)
    throw std::invalid_argument("--var '" + text + "': expected KEY=LO:HI");
  Variable v;
  v.key = parts.key;
  if (v.key.empty()) throw std::invalid_argument("--var '" + text + "': the key is empty");
  v.lo = parse_number(parts.lo, "--var " + v.key + " low bound");
  v.hi = parse_number(parts.hi, "--var " + v.key + " high bound");
  if (!(v.lo < v.hi))
    throw std::invalid_argument("--var " + v.key + ": the low bound must be below the high one");
  return v;
}

std::vector<std::string> metric_names() {
  return evaluation::metric_names(*model::quarter_car_plant({}));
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
                                          const scenario::ControllerSpec& c,
                                          const analysis::Frontier* frontier) {
  thread_local evaluation::Evaluation ev;  // its trace's storage reused
  evaluation::evaluate_into(ev, s, c);
  std::map<std::string, double> m;
  for (auto& [name, v] : ev.values())
    m[name] = v;
  if (frontier) {
    const auto& plant = dynamic_cast<const model::MechanicalPlant&>(*ev.plant);
    const auto rms =
        analysis::simulated_rms(ev.trace, plant, frontier->signal, analysis::settle_time_s(s));
    const double at = analysis::aw_at_travel(frontier->points, rms.travel_rms_m);
    m["aw_frontier_at_travel_m_s2"] = at;
    m["aw_excess_percent"] = 100 * (rms.aw_m_s2 / at - 1);  // NaN off the frontier's range
  }
  return m;
}

namespace {
// The frontier of the scenario's vehicle and road, when an objective or a constraint reads a
// metric that needs it (computed once: the controller's keys do not change it).
std::shared_ptr<const analysis::Frontier> frontier_if_needed(const TuneSpec& t,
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
  return std::make_shared<const analysis::Frontier>(
      analysis::frontier(base.vehicle, analysis::road_velocity_intensity(base)));
}
}  // namespace

TuneResult run_tune(const TuneSpec& t, const TuneHooks& hooks) {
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
  const scenario::ControllerSpec& start = tuned_controller(base, t.controller);
  for (const auto& v : t.variables) {
    if (v.key.rfind("input_scale.", 0) == 0) {
      const std::string idx = v.key.substr(12);
      const std::vector<double>* scale = scenario::input_scale(start);
      if (!scale)
        throw std::invalid_argument("--var " + v.key + ": a " + scenario::kind_name(start.kind()) +
                                    " controller has no input_scale");
      const std::size_t n = scale->size();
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
  const std::shared_ptr<const analysis::Frontier> frontier = frontier_if_needed(t, base);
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
      const auto metrics = run_metrics(s, tuned_controller(s, spec.controller), frontier.get());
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
  r.best_metrics = run_metrics(best, tuned_controller(best, t.controller), frontier.get());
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

void write_tune_results(const TuneSpec& t, const TuneResult& r, const std::string& folder) {
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(fs::path(folder) / name, std::ios::binary);
    f << text;
    if (!f.flush()) throw std::runtime_error(folder + "/" + name + ": cannot write");
  };
  // the finished run's state: --resume (with more --generations) continues from it
  std::vector<Evaluation> log = r.optimum.log;
  std::sort(log.begin(), log.end(), [](const Evaluation& a, const Evaluation& b) {
    if (a.generation != b.generation) return a.generation < b.generation;
    if (a.x != b.x) return a.x < b.x;
    return key_of(a.x) < key_of(b.x);  // 0 and -0
  });
  std::string ev = evaluations_header(t);
  for (const auto& e : log)
    ev += evaluation_row(e);
  std::string h = kHistoryHeader;
  for (const auto& row : r.optimum.history)
    h += history_row(row);
  write("evaluations.csv", ev);
  write("history.csv", h);
  write(kCheckpointFile, checkpoint_text(t, true, static_cast<unsigned>(r.optimum.history.size()),
                                         log.size(), ev.size(), h.size()));

  std::string header = "# ridelab tune: " + t.controller + " in " + t.scenario_path + ", " +
                       to_string(t.options.algorithm) + ", " +
                       std::to_string(t.options.generations) + " generations x " +
                       std::to_string(t.options.population) + " x " +
                       std::to_string(r.optimum.islands) + " islands, seed " +
                       std::to_string(t.options.seed) + "\n# objective:";
  for (const auto& o : t.objectives)
    header += " " + o.text() + ";";
  header += r.feasible() ? "\n# tuned:" : "\n# the best point found:";
  for (const auto& o : r.best)
    header += " " + o.key + " = " + o.value + ";";
  if (!r.feasible()) {
    header += "\n# NOT A TUNED RESULT: no feasible point was found; at this point";
    for (const auto& v : r.violations)
      header += " " + v.constraint + " is violated" +
                (std::isnan(v.by) ? std::string(" (no value)")
                                  : " by " + shortest_number(v.by) + " (" + v.metric + " = " +
                                        shortest_number(v.value) + ")") +
                ";";
  }
  // a name and an output folder of its own, so that running it does not overwrite the original
  const std::string tuned_name = scenario::read_scenario(t.scenario_path).name +
                                 (r.feasible() ? "-tuned-" : "-infeasible-") + t.controller;
  auto with_name = r.best;
  with_name.push_back({"name", "\"" + tuned_name + "\""});
  with_name.push_back({"output.dir", "\"out/" + tuned_name + "\""});
  const std::string best_name = r.feasible() ? "best.toml" : "best-infeasible.toml";
  write(best_name, header + "\n" + scenario::scenario_text(t.scenario_path, with_name));
  if (!r.optimum.pareto.empty()) {
    std::string pc;
    for (const auto& v : t.variables)
      pc += v.key + ",";
    for (std::size_t k = 0; k < t.objectives.size(); ++k)
      pc += "objective_" + std::to_string(k + 1) + (k + 1 < t.objectives.size() ? "," : "\n");
    for (const auto& [x, f] : r.optimum.pareto) {
      std::string row;
      for (double v : x)
        row += shortest_number(v) + ",";
      for (std::size_t k = 0; k < f.size(); ++k)
        row += shortest_number(f[k]) + (k + 1 < f.size() ? "," : "\n");
      pc += row;
    }
    write("pareto.csv", pc);
  }
  if (!r.feasible()) return;  // a comparison of a point that breaks the constraints says nothing
  const std::string best_path = (fs::path(folder) / best_name).string();
  const scenario::Scenario best = scenario::read_scenario(best_path);
  // a FIS controller's tuned FIS, its warps and scales folded in, in physical units: what
  // MATLAB's or Octave's evalfis gives the controller's output for the raw signals
  const scenario::ControllerSpec& tuned = tuned_controller(best, t.controller);
  switch (tuned.kind()) {
    case scenario::ControllerKind::fuzzy:
    case scenario::ControllerKind::blend:
    case scenario::ControllerKind::fuzzy_c:
    case scenario::ControllerKind::fuzzy_pid:
      try {
        write("best_" + t.controller + ".fis", fuzzy::write_fis(scenario::physical_fis(tuned).fis));
      } catch (const std::invalid_argument&) {
        // a fuzzy_pid whose schedule moves no gain: it has no FIS in the gains' units
      }
      break;
    default:
      break;
  }
  // the tuned scenario's controllers on three roads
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
  const auto names = evaluation::metric_names(*model::make_plant(best.vehicle));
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
          c += "," + shortest_number(m.at(n));
      } catch (const sim::SimulationError&) {
        for (std::size_t k = 0; k < names.size(); ++k)
          c += ",";
      }
      c += "\n";
    }
  }
  write("comparison.csv", c);
}

void CheckpointFiles::write_empty(const TuneSpec& t, const std::string& folder) {
  const std::string ev = evaluations_header(t), h = kHistoryHeader;
  write_whole(fs::path(folder) / "evaluations.csv", ev);
  write_whole(fs::path(folder) / "history.csv", h);
  write_whole(fs::path(folder) / kCheckpointFile,
              checkpoint_text(t, false, 0, 0, ev.size(), h.size()));
}

CheckpointFiles CheckpointFiles::open(const TuneSpec& t, const std::string& dir) {
  const fs::path d(dir);
  const std::string what = "--resume: '" + dir + "'";
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(d, ec)))
    throw std::invalid_argument(
        what + (fs::exists(fs::symlink_status(d, ec)) ? " is not a folder" : " does not exist") +
        "; nothing to resume (run without --resume to start)");
  if (!fs::is_regular_file(d / kCheckpointFile) || !fs::is_regular_file(d / report::kOutputMarker))
    throw std::invalid_argument(what + " holds no checkpoint of ridelab tune (no " +
                                std::string(kCheckpointFile) +
                                "); nothing to resume (run without --resume to start)");
  std::vector<std::string> inputs = {t.scenario_path};
  try {
    inputs = scenario::input_files(scenario::read_scenario(t.scenario_path));
  } catch (const scenario::ScenarioError&) {
    // reported with its context when the run is validated
  }
  if (const std::string why = report::output_refusal(dir, inputs, true); !why.empty())
    throw std::invalid_argument(what + ": " + why);
  if (!report::output_refusal(dir, inputs, false).empty()) {
    // files a run did not write: the result could not replace the folder at the end
    std::string other;
    for (const auto& e : fs::recursive_directory_iterator(d))
      if (!e.is_directory() && !is_run_file(e.path().lexically_relative(d).string())) {
        other = e.path().lexically_relative(d).string();
        break;
      }
    throw std::invalid_argument(what + " also holds '" + other +
                                "', which ridelab did not write; move it away to resume");
  }
  toml::table root;
  try {
    root = toml::parse_file((d / kCheckpointFile).string());
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(what + ": " + kCheckpointFile + " is damaged (" +
                                std::string(e.description()) + "); run without --resume");
  }
  const toml::table* run = root["run"].as_table();
  for (const auto& [field, value] : identity(t)) {
    const auto saved = run ? (*run)[field].value<std::string>() : std::nullopt;
    if (saved && *saved == value) continue;
    const std::string again =
        "; resume with the settings it was made with (the command printed when it stopped), "
        "or run without --resume to start again";
    if (field == "scenario_text" || field == "inputs_text")
      throw std::invalid_argument(what + ": the checkpoint is from another run: " +
                                  (field == "scenario_text"
                                       ? "the text of " + t.scenario_path
                                       : std::string("a file the scenario reads (.fis, road)")) +
                                  " changed since it was made" + again);
    throw std::invalid_argument(what + ": the checkpoint is from another run: its " +
                                field_label(field) + " is " +
                                (saved ? "'" + *saved + "'" : std::string("missing")) +
                                ", this command's is '" + value + "'" + again);
  }
  CheckpointFiles c(t, dir);
  const auto number = [&](const char* key) -> std::uintmax_t {
    const auto v = root[key].value<std::int64_t>();
    if (!v || *v < 0)
      throw std::invalid_argument(what + ": " + kCheckpointFile + " is damaged (no " + key +
                                  "); run without --resume");
    return static_cast<std::uintmax_t>(*v);
  };
  c.done_ = static_cast<unsigned>(number("generations_done"));
  c.rows_ = static_cast<std::size_t>(number("evaluation_rows"));
  c.history_rows_ = c.done_;
  c.evaluations_bytes_ = number("evaluations_bytes");
  c.history_bytes_ = number("history_bytes");
  // drop what a save that did not finish appended beyond what the checkpoint vouches for
  for (const auto& [name, bytes] : {std::pair{"evaluations.csv", c.evaluations_bytes_},
                                    std::pair{"history.csv", c.history_bytes_}}) {
    const fs::path f = d / name;
    const auto size = fs::file_size(f, ec);
    if (ec || size < bytes)
      throw std::invalid_argument(what + ": " + name + " is shorter than " + kCheckpointFile +
                                  " says; run without --resume");
    if (size > bytes) fs::resize_file(f, bytes);
  }
  std::ifstream in(d / "evaluations.csv", std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != evaluations_header(t))
    throw std::invalid_argument(what +
                                ": evaluations.csv has other columns than this command's "
                                "variables, objectives and constraints; run without --resume");
  const std::size_t nx = t.variables.size(), nf = t.objectives.size() + 1 + t.constraints.size();
  while (std::getline(in, line)) {
    Evaluation e;
    if (!parse_evaluation(line, nx, nf, e))
      throw std::invalid_argument(what + ": evaluations.csv row " +
                                  std::to_string(c.evaluations_.size() + 1) +
                                  " is damaged; run without --resume");
    c.evaluations_.push_back(std::move(e));
  }
  if (c.evaluations_.size() != c.rows_)
    throw std::invalid_argument(
        what + ": evaluations.csv has " + std::to_string(c.evaluations_.size()) + " rows, " +
        kCheckpointFile + " says " + std::to_string(c.rows_) + "; run without --resume");
  return c;
}

void CheckpointFiles::save(const Checkpoint& s) {
  if (s.generations_done <= done_ && s.evaluations.size() <= rows_) return;
  const fs::path d(dir_);
  if (s.evaluations.size() > rows_) {
    std::string text;
    for (std::size_t i = rows_; i < s.evaluations.size(); ++i)
      text += evaluation_row(s.evaluations[i]);
    append(d / "evaluations.csv", text);
    evaluations_bytes_ += text.size();
    rows_ = s.evaluations.size();
  }
  if (s.history.size() > history_rows_) {
    std::string text;
    for (std::size_t i = history_rows_; i < s.history.size(); ++i)
      text += history_row(s.history[i]);
    append(d / "history.csv", text);
    history_bytes_ += text.size();
    history_rows_ = s.history.size();
  }
  done_ = std::max(done_, s.generations_done);
  write_toml(false);
}

bool CheckpointFiles::unfinished_in(const std::string& dir) {
  const fs::path file = fs::path(dir) / kCheckpointFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (1u << 20)) return false;
  try {
    const toml::table t = toml::parse_file(file.string());
    const auto finished = t["finished"].value<bool>();
    return finished && !*finished;
  } catch (const toml::parse_error&) {
    return false;
  }
}

void CheckpointFiles::write_toml(bool finished) const {
  // written beside DIR, then renamed into it: DIR never holds a file its marker does not list
  fs::path target = fs::absolute(dir_).lexically_normal();
  while (!target.has_filename() && target.has_parent_path() && target != target.root_path())
    target = target.parent_path();
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".checkpoint-" +
                                               std::to_string(::getpid()) + ".tmp");
  write_whole(tmp,
              checkpoint_text(spec_, finished, done_, rows_, evaluations_bytes_, history_bytes_),
              true);
  fs::rename(tmp, target / kCheckpointFile);
}

}  // namespace ridelab::tune
