#include "ridelab/scenario/scenario.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/scenario/kinds.hpp"
#include "ridelab/scenario/profile_file.hpp"
#include "ridelab/scenario/toml_file.hpp"
#include "ridelab/sim/resolution.hpp"
#include "ridelab/text.hpp"

namespace ridelab::scenario {
namespace {

using detail::TableReader;

const toml::table& sub_table(TableReader& parent, const std::string& key,
                             const toml::table& empty) {
  const toml::table* t = parent.sub_table(key);
  return t ? *t : empty;
}

// Sets `o.key` in `root` to `o.value`, creating tables on the way.
void apply_override(toml::table& root, const Override& o, const std::string& path) {
  const auto fail = [&](const std::string& msg) {
    throw ScenarioError(path, 0, o.key, "cannot set it to " + excerpt(o.value) + ": " + msg, true);
  };
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = o.key.find('.', b);
    parts.push_back(o.key.substr(b, e == std::string::npos ? e : e - b));
    if (parts.back().empty()) fail("empty part in the key");
    if (e == std::string::npos) break;
    b = e + 1;
  }
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part == "controllers") {
      toml::array* arr = (*t)[part].as_array();
      if (!arr || i + 2 >= parts.size())
        fail("expected controllers.NAME.KEY or controllers.INDEX.KEY");
      const std::string& which = parts[++i];
      toml::table* found = nullptr;
      std::string names;
      for (std::size_t k = 0; k < arr->size(); ++k) {
        toml::table* c = (*arr)[k].as_table();
        if (!c) continue;
        const std::string name = (*c)["name"].value_or(std::string());
        names += (names.empty() ? "" : ", ") + name;
        if (name == which || std::to_string(k) == which) found = c;
      }
      if (!found) fail("no controller " + excerpt(which) + "; the scenario has " + names);
      t = found;
      continue;
    }
    toml::node* n = t->get(part);
    if (!n) {
      t->insert(part, toml::table{});
      n = t->get(part);
    }
    if (!n->is_table()) fail(excerpt(part) + " is not a table");
    t = n->as_table();
  }
  // the value as TOML, else as a string
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value);
  } catch (const toml::parse_error&) {
    parsed.insert("v", o.value);
  }
  // rebuilt without the source position of the parsed text, so that errors say "overridden"
  const std::function<void(const toml::node&, toml::array*)> put = [&](const toml::node& n,
                                                                       toml::array* into) {
    auto place = [&](auto&& v) {
      if (into)
        into->push_back(std::forward<decltype(v)>(v));
      else
        t->insert_or_assign(parts.back(), std::forward<decltype(v)>(v));
    };
    if (auto i = n.as_integer()) return place(i->get());
    if (auto d = n.as_floating_point()) return place(d->get());
    if (auto b = n.as_boolean()) return place(b->get());
    if (auto str = n.as_string()) return place(str->get());
    if (auto a = n.as_array()) {
      toml::array out;
      for (const auto& e : *a)
        put(e, &out);
      return place(std::move(out));
    }
    fail("unsupported value (tables, dates and times cannot be overridden)");
  };
  put(*parsed.get("v"), nullptr);
}

// A scenario name, a controller name: a plain file name (they name out/<scenario> and
// traces/<controller>.csv). "" when `name` is one, else what is wrong with it.
std::string plain_name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name == "." || name == "..") return "must not be '.' or '..'";
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (!(c < 0x80 && std::isalnum(c)) && c != '-' && c != '_' && c != '.')
      return "must be a plain file name (letters, digits, '-', '_', '.'), got " + excerpt(name);
  }
  return "";
}

}  // namespace

namespace detail {

namespace {
Doc name_doc() {
  return {.what = "The scenario's name, a plain file name (out/<name>).",
          .shown_default = "(the file's stem)"};
}
}  // namespace

void read_header(TableReader& top, Scenario& s) {
  if (top.has("name")) {
    s.name = top.string("name", "", name_doc());
    if (const std::string bad = plain_name_problem(s.name); !bad.empty()) top.fail("name", bad);
  } else {
    top.string("name", "", name_doc());  // documented (and counted as read) either way
    s.name = std::filesystem::path(s.path).stem().string();
    if (const std::string bad = plain_name_problem(s.name); !bad.empty() && !top.describing())
      top.fail("name", "is not given and the file's name " + excerpt(s.name) +
                           " is not a plain name (letters, digits, '-', '_', '.'): add name = "
                           "\"...\"");
  }
  s.description = top.string("description", "", {.what = "One line about the scenario."});
}

void read_simulation(TableReader& r, sim::SimConfig& sim) {
  sim.duration_s = r.positive(
      "duration_s", sim.duration_s,
      {.what = "Length of the run; its trace (every signal at every controller sample, 8 bytes "
               "each) must fit in 2 GiB."});
  sim.step_s = r.positive(
      "step_s", sim.step_s,
      {.what = "Integration step (RK4's; dopri5's largest first step; exact ignores it).",
       .range = noted(above(0),
                      "a whole fraction of 1 / controller_rate_hz, at least a "
                      "millionth of it")});
  sim.controller_rate_hz =
      r.positive("controller_rate_hz", sim.controller_rate_hz,
                 {.what = "Rate at which the controllers are sampled (the forces held in between); "
                          "duration_s * controller_rate_hz >= 8."});
  const std::string solver = r.string(
      "solver", "rk4",
      {.what = "Integrator: RK4, odeint's RK4, adaptive Dormand-Prince, or the exact solution "
               "of a linear plant over each controller period.",
       .choices = {"rk4", "rk4-odeint", "dopri5", "exact"}});
  if (solver == "rk4")
    sim.solver = sim::Solver::rk4;
  else if (solver == "rk4-odeint")
    sim.solver = sim::Solver::rk4_odeint;
  else if (solver == "dopri5")
    sim.solver = sim::Solver::dopri5;
  else if (solver == "exact")
    sim.solver = sim::Solver::exact;
  else
    r.fail("solver",
           excerpt(solver) + " is not a solver; expected rk4, rk4-odeint, dopri5 or exact");
  sim.dopri5_tolerance =
      r.positive("dopri5_tolerance", sim.dopri5_tolerance,
                 {.what = "Absolute and relative error tolerance of dopri5.", .unit = ""});
  r.check([&] { sim.validate(); });
  // every metric needs a few samples: a run too short for them is an input error, here
  if (!r.describing() && sim.samples() < metrics::kMinTraceSamples)
    r.fail(
        "duration_s",
        "the run is too short: it needs at least " + std::to_string(metrics::kMinTraceSamples) +
            " controller samples (duration_s * controller_rate_hz >= " +
            std::to_string(metrics::kMinTraceSamples) + "), got " + shown_number(sim.duration_s) +
            " s * " + shown_number(sim.controller_rate_hz) +
            " Hz = " + std::to_string(sim.samples()) + "; at this rate duration_s >= " +
            shown_number(static_cast<double>(metrics::kMinTraceSamples) / sim.controller_rate_hz));
}

void read_metrics(TableReader& r, Scenario& s, const std::filesystem::path& base) {
  auto& m = s.metrics;
  // a run starts from rest (the vehicle at static equilibrium, no input before t = 0): its
  // record's FDS oscillators start at rest too and count every cycle (metrics/fatigue.hpp)
  s.protection.fds_start = metrics::FdsStart::rest;
  m.bump_stop_m =
      r.number("bump_stop_m", m.bump_stop_m,
               {.what = "Suspension travel to the bump stop, either way.", .range = above(0)});
  m.fragility_g =
      r.number("fragility_g", m.fragility_g,
               {.what = "The goods' limit on the floor acceleration.", .range = above(0)});
  const auto band =
      r.numbers("grms_band_hz", {m.grms_low_hz, m.grms_high_hz},
                {.what = "[low, high]: the band of Grms (clipped to the Nyquist frequency).",
                 .range = noted("0 <= low < high")});
  if (band.size() != 2)
    r.fail("grms_band_hz",
           "expected [low, high] in Hz, got " + std::to_string(band.size()) + " numbers");
  m.grms_low_hz = band[0];
  m.grms_high_hz = band[1];
  r.check([&] { m.validate(); });
  auto& p = s.protection;
  p.grms_low_hz = m.grms_low_hz;
  p.grms_high_hz = m.grms_high_hz;
  const double segment = r.number(
      "psd_segment", 0,
      {.what = "Samples per Welch segment of the PSDs (0: chosen from the record).",
       .unit = "samples",
       .range = noted(whole_within(0, 1e9),
                      "0 or at least 16, no prime factor above 7, at most the run's samples"),
       .enforce = "expected a whole number of samples (0: chosen from the record)"});
  p.psd_segment = static_cast<std::size_t>(segment);
  p.srs_q =
      r.number("srs_q", p.srs_q,
               {.what = "Quality factor of the shock response spectrum.", .range = above(0.5)});
  const auto given_band = [&](const char* key, double& lo, double& hi, bool& given,
                              const char* what) {
    const auto v = r.numbers(
        key, {lo, hi},
        {.what = what, .range = noted("0 < low < high, high below the Nyquist frequency")});
    if (!r.has(key)) return;
    if (v.size() != 2)
      r.fail(key, "expected [low, high] in Hz, got " + std::to_string(v.size()) + " numbers");
    lo = v[0], hi = v[1], given = true;
  };
  given_band("srs_band_hz", p.srs_low_hz, p.srs_high_hz, p.srs_band_given,
             "[low, high]: the natural frequencies of the SRS (12 per octave).");
  p.fatigue_b = r.number(
      "fatigue_b", p.fatigue_b,
      {.what = "Basquin exponent b of the fatigue damage spectrum.", .range = Range{0, 30, true}});
  p.fds_q =
      r.number("fds_q", p.fds_q,
               {.what = "Quality factor of the fatigue damage spectrum.", .range = above(0.5)});
  given_band("fds_band_hz", p.fds_low_hz, p.fds_high_hz, p.fds_band_given,
             "[low, high]: the natural frequencies of the FDS.");
  p.rms_window_given = r.has("rms_window_s");
  p.rms_window_s = r.number(
      "rms_window_s", p.rms_window_s,
      {.what = "Window of the moving RMS.", .range = noted(above(0), "at most duration_s")});
  p.critical_delta_v_m_s =
      r.number("critical_delta_v_m_s", 0,
               {.what = "Damage boundary: the critical velocity change (0: none; needs "
                        "critical_acceleration_g).",
                .range = at_least(0)});
  p.critical_acceleration_g =
      r.number("critical_acceleration_g", 0,
               {.what = "Damage boundary: the critical acceleration (0: none; needs "
                        "critical_delta_v_m_s).",
                .range = at_least(0)});
  r.check([&] { p.validate(); });
  // how Table 2 is read off the runs: what `ridelab fit` found the paper's tooling may have done
  s.table2.record_step_s = r.number(
      "table2_record_step_s", 0,
      {.what = "Table 2 read from the trace every this long, in whole controller periods (0: "
               "every sample): a fit of the paper's recording (docs/reproduction.md).",
       .range = within(0, 1e3),
       .enforce = "expected a time >= 0 (0: every controller sample)"});
  s.table2.acceleration = r.string(
      "table2_acceleration", "exact",
      {.what = "Table 2's relative acceleration: as simulated, or differenced from the recorded "
               "relative velocity (backward or central), as a Simulink Derivative block would.",
       .choices = {"exact", "backward", "central"}});
  if (!r.describing() && s.table2.acceleration != "exact" && s.table2.acceleration != "backward" &&
      s.table2.acceleration != "central")
    r.fail("table2_acceleration",
           "'" + s.table2.acceleration + "': expected exact, backward or central");
  {  // against the record the run will make: sampled at the controller rate
    const double rate = s.sim.controller_rate_hz, nyquist = rate / 2;
    const double samples = std::floor(s.sim.duration_s * rate + 1e-9) + 1;
    if (p.srs_band_given && p.srs_high_hz >= nyquist)
      r.fail("srs_band_hz", "reaches " + shown_number(p.srs_high_hz) +
                                " Hz, at or beyond the Nyquist frequency of the record (" +
                                shown_number(nyquist) + " Hz at the controller rate)");
    if (p.fds_band_given && p.fds_high_hz >= nyquist)
      r.fail("fds_band_hz", "reaches " + shown_number(p.fds_high_hz) +
                                " Hz, at or beyond the Nyquist frequency of the record (" +
                                shown_number(nyquist) + " Hz at the controller rate)");
    if (static_cast<double>(p.psd_segment) > samples)
      r.fail("psd_segment", std::to_string(p.psd_segment) + " samples is longer than the run (" +
                                shown_number(samples) + " samples at the controller rate)");
    if (r.has("rms_window_s") && p.rms_window_s > s.sim.duration_s)  // a default one costs
      // the analyses of a shorter run (with a note), not the run
      r.fail("rms_window_s", shown_number(p.rms_window_s) + " s is longer than the run (" +
                                 shown_number(s.sim.duration_s) + " s)");
  }
  const auto names = r.strings(
      "profiles", {},
      {.what = "Truck test profiles to compare with: names of data/profiles, or .toml files "
               "relative to the scenario.",
       .shown_default = "(every shipped profile)"});
  if (!r.has("profiles")) {
    s.profiles = builtin_profiles();
  } else {
    const toml::node* n = r.node("profiles");
    const toml::array* arr = n->as_array();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& name = names[i];
      const toml::node* at = arr ? arr->get(i) : n;
      if (is_profile_file(name)) {
        const std::string file = (base / name).string();
        s.profile_files.push_back(file);
        s.profiles.push_back(read_psd_profile(file));  // its errors name it and the line
        if (s.profiles.back().frequency_hz.front() >= s.sim.controller_rate_hz / 2)
          r.fail(at, "profiles",
                 file + " starts at " + shown_number(s.profiles.back().frequency_hz.front()) +
                     " Hz, at or beyond the run's Nyquist frequency (" +
                     shown_number(s.sim.controller_rate_hz / 2) + " Hz at the controller rate)");
      } else {
        try {
          s.profiles.push_back(find_builtin_profile(name));
        } catch (const std::invalid_argument& e) {
          r.fail(at, "profiles", e.what());
        }
      }
    }
  }
}

void read_output(TableReader& r, Scenario& s) {
  s.output_dir = r.string("dir", "",
                          {.what = "Where simulate writes without --out (relative to the "
                                   "working directory).",
                           .shown_default = "\"\" (out/<name>)"});
  s.write_traces =
      r.boolean("traces", true, {.what = "Write each controller's per-sample trace CSV."});
}

std::string read_controller_name(TableReader& r) {
  const std::string name = r.required_string(
      "name", {.what = "The controller's name, a plain file name (traces/<name>.csv)."});
  if (const std::string bad = plain_name_problem(name); !bad.empty() && !r.describing())
    r.fail("name", bad);
  return name;
}

std::string read_controller_kind(TableReader& r) {
  return r.required_string("kind", {.what = "The controller.", .choices = controller_kinds()});
}

}  // namespace detail

namespace {

// Larger scenario files are refused unread (a scenario is a page of keys).
constexpr std::size_t kMaxScenarioBytes = 16u << 20;

toml::table parse_scenario(const std::string& path) {
  const std::string text = detail::toml_file_text(path, "scenario", kMaxScenarioBytes);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path, e.source().begin.line, "", std::string(e.description()));
  }
}

}  // namespace

Scenario read_scenario(const std::string& path) {
  return read_scenario(path, {});
}

std::string scenario_text(const std::string& path, const std::vector<Override>& overrides,
                          const std::string& relative_to) {
  toml::table root = parse_scenario(path);
  for (const Override& o : overrides)
    apply_override(root, o, path);
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();
  const std::filesystem::path to = relative_to.empty()
                                       ? std::filesystem::path()
                                       : std::filesystem::absolute(relative_to).lexically_normal();
  auto absolute = [&](toml::table* t, const char* key) {
    if (!t) return;
    const auto f = (*t)[key].value<std::string>();
    if (!f) return;
    std::filesystem::path file(*f);
    if (file.is_relative()) file = (base / file).lexically_normal();
    t->insert_or_assign(key, to.empty() ? file.string() : file.lexically_relative(to).string());
  };
  absolute(root["road"].as_table(), "file");
  if (toml::array* arr = root["controllers"].as_array())
    for (auto& c : *arr)
      absolute(c.as_table(), "fis");
  std::ostringstream out;
  out << root << "\n";
  return detail::shortest_floats(out.str());
}

Scenario read_scenario(const std::string& path, const std::vector<Override>& overrides) {
  toml::table root = parse_scenario(path);
  for (const Override& o : overrides)
    apply_override(root, o, path);
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  Scenario s;
  s.path = path;
  const toml::table empty;
  TableReader top(root, "", path);
  detail::read_header(top, s);

  {  // [simulation]
    TableReader r(sub_table(top, "simulation", empty), "simulation", path);
    detail::read_simulation(r, s.sim);
    r.finish({"duration_s", "step_s", "controller_rate_hz", "solver", "dopri5_tolerance"});
  }
  {  // [vehicle]
    TableReader r(sub_table(top, "vehicle", empty), "vehicle", path);
    s.vehicle = detail::read_vehicle(r);
    r.finish();
    // an explicit fixed step must resolve the stiffest mode (a stiff packaging, a light cargo)
    const auto plant = model::make_plant(s.vehicle);
    if (s.sim.solver == sim::Solver::rk4 || s.sim.solver == sim::Solver::rk4_odeint) {
      const double rate = model::fastest_rate_rad_s(model::mechanical_model(s.vehicle));
      if (s.sim.step_s * rate > model::kMaxRk4StepTimesRate) {
        TableReader sim_table(sub_table(top, "simulation", empty), "simulation", path);
        sim_table.fail("step_s", shown_number(s.sim.step_s) +
                                     " s is too long for this vehicle's fastest "
                                     "motion (|lambda| = " +
                                     shown_number(rate) + " rad/s, " +
                                     shown_number(rate / (2 * 3.141592653589793)) +
                                     " Hz): RK4 would be unstable or wrong; use step_s <= " +
                                     shown_number(model::kMaxRk4StepTimesRate / rate) +
                                     " s (a whole fraction of the controller period)" +
                                     (plant->linear() ? ", or solver = \"exact\"" : ""));
      }
    }
    if (s.sim.solver == sim::Solver::exact && !plant->linear()) {
      TableReader sim_table(sub_table(top, "simulation", empty), "simulation", path);
      sim_table.fail("solver",
                     "\"exact\" needs a linear plant, and this " + model::kind_name(s.vehicle) +
                         " carries unrestrained cargo (restrained = false), which can leave its "
                         "packaging; use rk4 (or dopri5)");
    }
  }
  {  // [road]
    TableReader r(sub_table(top, "road", empty), "road", path);
    detail::RoadRead road = detail::read_road(r, {base, s.sim.duration_s});
    r.finish();
    s.road = std::move(road.profile);
    s.road_file = std::move(road.file);
    s.road_speed_m_per_s = road.speed_m_per_s;
    // the road's content against what the step and the controller rate resolve: refused at the
    // road's key when clearly beyond them, a warning near them (one check for every command)
    const sim::RoadResolution resolution = sim::road_resolution(s.road, s.sim);
    if (resolution.verdict == sim::RoadResolution::Verdict::unresolved)
      r.fail(resolution.road_key == "speed_m_per_s" && r.has("speed_km_h") ? "speed_km_h"
                                                                           : resolution.road_key,
             resolution.message);
    s.warnings = resolution.warnings;
    // a vehicle with axles apart meets the road at each axle in turn
    if (const double wheelbase = detail::wheelbase_m(s.vehicle);
        wheelbase > 0 && !(s.road_speed_m_per_s > 0))
      r.fail("speed_m_per_s", "is required for model = \"" + model::kind_name(s.vehicle) +
                                  "\" on a road in time (kind = \"" + road::kind_name(s.road) +
                                  "\"): the rear wheel meets the road wheelbase / speed (" +
                                  shown_number(wheelbase) +
                                  " m / speed) after the front one; give the travel speed in m/s");
  }
  {  // [actuator]
    TableReader r(sub_table(top, "actuator", empty), "actuator", path);
    s.actuator = detail::read_actuator(r);
    r.finish();
  }
  {  // the trace a run records must fit in memory: refused here, not a std::bad_alloc later
    const auto plant = model::make_plant(s.vehicle);
    try {
      sim::check_trace_memory(s.sim, sim::recorded_columns(*plant, s.actuator));
    } catch (const FieldError& e) {
      TableReader sim_table(sub_table(top, "simulation", empty), "simulation", path);
      sim_table.fail(e.field(), e.message());
    }
  }
  {  // [metrics]
    TableReader r(sub_table(top, "metrics", empty), "metrics", path);
    detail::read_metrics(r, s, base);
    r.finish({"bump_stop_m", "fragility_g", "grms_band_hz", "profiles", "psd_segment", "srs_q",
              "srs_band_hz", "fatigue_b", "fds_q", "fds_band_hz", "rms_window_s",
              "critical_delta_v_m_s", "critical_acceleration_g"});
  }
  {  // [output]
    TableReader r(sub_table(top, "output", empty), "output", path);
    detail::read_output(r, s);
    r.finish({"dir", "traces"});
  }
  {  // [[controllers]]
    const toml::node* n = top.node("controllers");
    if (!n) top.fail(nullptr, "controllers", "at least one [[controllers]] entry is required");
    const toml::array* arr = n->as_array();
    if (!arr || arr->empty()) top.fail(n, "controllers", "expected [[controllers]] tables");
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::table* t = (*arr)[i].as_table();
      if (!t) top.fail(&(*arr)[i], "controllers", "expected [[controllers]] tables");
      TableReader r(*t, "controllers[" + std::to_string(i) + "]", path);
      ControllerSpec c;
      c.name = detail::read_controller_name(r);
      if (!names.insert(c.name).second)
        r.fail("name", "duplicate controller name '" + c.name + "'");
      const std::string kind = detail::read_controller_kind(r);
      c.params = detail::read_controller(r, kind, base);
      r.finish();
      // states_from: an lqr controller read before this one, whose design this one reads
      FuzzySpec* states = fuzzy_part(c);
      if (states && !states->states_from.empty()) {
        const auto lqr =
            std::find_if(s.controllers.begin(), s.controllers.end(),
                         [&](const ControllerSpec& o) { return o.name == states->states_from; });
        if (lqr == s.controllers.end() || lqr->kind() != ControllerKind::lqr) {
          std::string lqrs;
          for (const auto& o : s.controllers)
            if (o.kind() == ControllerKind::lqr) lqrs += (lqrs.empty() ? "" : ", ") + o.name;
          r.fail("states_from",
                 "controller '" + c.name + "': '" + states->states_from +
                     (lqr == s.controllers.end() ? "' is not a controller above this one"
                                                 : "' is not an lqr controller") +
                     " (the lqr controllers above: " + (lqrs.empty() ? "none" : lqrs) + ")");
        }
        states->states_design = std::get<LqrSpec>(lqr->params).design;
      }
      // the .fis must exist and parse, and it and the mapping must fit the controller (on the
      // scenario's plant, for a FIS on an LQR's design states)
      if (const std::string fis = fis_path(c); !fis.empty()) {
        const std::string who = "controller '" + c.name + "': ";
        try {
          if (states && states->states_design) {
            const auto plant = model::make_plant(s.vehicle);
            BuildContext ctx;
            ctx.plant = plant.get();
            ctx.controller_rate_hz = s.sim.controller_rate_hz;
            ctx.road_intensity_m2_s3 = design_road_intensity(s.road, s.road_speed_m_per_s);
            (void)make_controller(c, ctx);
          } else {
            (void)make_controller(c);
          }
        } catch (const fuzzy::FisError& e) {
          r.fail("fis", who + e.what());
        } catch (const FieldError& e) {
          r.fail(r.key_of(e.field(), {}),
                 who + (e.field() == "fis" ? fis + ": " : "") + e.message());
        } catch (const std::invalid_argument& e) {
          r.fail("fis", who + e.what());
        }
      }
      // a velocity estimate's high pass well below the controller rate (at f T = 1 / pi its
      // Tustin pole reaches 0; beyond, the estimate alternates in sign)
      const FuzzySpec* fz = fuzzy_part(c);
      if (fz && fz->mapping.velocity_highpass_hz >= s.sim.controller_rate_hz / 10)
        r.fail("velocity_highpass_hz", "controller '" + c.name +
                                           "': " + shown_number(fz->mapping.velocity_highpass_hz) +
                                           " Hz must be below a tenth of controller_rate_hz (" +
                                           shown_number(s.sim.controller_rate_hz / 10) + " Hz)");
      // an LQR must be solvable for this vehicle at this controller rate
      if (c.kind() == ControllerKind::lqr || c.kind() == ControllerKind::mpc) {
        const std::string who = "controller '" + c.name + "': ";
        try {
          const auto plant = model::make_plant(s.vehicle);
          BuildContext ctx;
          ctx.plant = plant.get();
          ctx.controller_rate_hz = s.sim.controller_rate_hz;
          ctx.road_intensity_m2_s3 = design_road_intensity(s.road, s.road_speed_m_per_s);
          ctx.actuator_spec = &s.actuator;
          (void)make_controller(c, ctx);
        } catch (const FieldError& e) {
          r.fail(r.key_of(e.field(), {}), who + e.message());
        } catch (const linalg::SolveError& e) {
          r.fail("kind", who + "the LQR cannot be designed for this vehicle: " + e.what());
        } catch (const std::invalid_argument& e) {
          r.fail("kind", who + e.what());
        }
      }
      s.controllers.push_back(std::move(c));
    }
  }
  top.finish({"name", "description", "simulation", "vehicle", "road", "actuator", "metrics",
              "output", "controllers"});
  return s;
}

std::vector<std::string> input_files(const Scenario& s) {
  std::vector<std::string> files = {s.path};
  if (!s.road_file.empty()) files.push_back(s.road_file);
  for (const auto& p : s.profile_files)
    files.push_back(p);
  for (const auto& c : s.controllers)
    if (std::string fis = fis_path(c); !fis.empty()) files.push_back(std::move(fis));
  return files;
}

}  // namespace ridelab::scenario
