// The controller kinds, registered once: name, reader (the kind's own keys of a
// [[controllers]] table into its spec) and builder (spec to controller).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/kind_names.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/scenario/kinds.hpp"

namespace ridelab::scenario {
namespace {

using detail::above;
using detail::at_least;
using detail::Doc;
using detail::noted;
using detail::Range;
using detail::TableReader;
using detail::whole_within;

control::PidGains read_pid(TableReader& r) {
  control::PidGains g;
  g.kp = r.number("kp", g.kp,
                  {.what = "Proportional gain on the error e = -(deflection).", .unit = "N/m"});
  g.ki = r.number("ki", g.ki, {.what = "Integral gain.", .unit = "N/(m s)"});
  g.kd = r.number("kd", g.kd, {.what = "Derivative gain.", .unit = "N s/m"});
  g.derivative_filter_hz =
      r.number("derivative_filter_hz", g.derivative_filter_hz,
               {.what = "Cut-off of a first-order filter on the derivative (0: ideal derivative).",
                .range = at_least(0)});
  g.output_limit_N =
      r.number("output_limit_N", g.output_limit_N,
               {.what = "Limit on |u| of the PID.", .range = noted(above(0), "inf: none")});
  g.anti_windup =
      r.boolean("anti_windup", g.anti_windup,
                {.what = "With a limit: stop integrating while the output is saturated."});
  r.check([&] { g.validate(); });
  return g;
}

// fis, centroid, points, out_of_range
void read_eval(TableReader& r, const std::filesystem::path& base, std::string& fis_path,
               fuzzy::EvalOptions& eval) {
  const std::string centroid =
      r.string("centroid", "sampled",
               {.what = "Defuzzification: MATLAB's sampled centroid, or the exact one.",
                .choices = {"sampled", "exact"}});
  if (centroid != "sampled" && centroid != "exact")
    r.fail("centroid", "expected sampled or exact, got " + excerpt(centroid));
  eval.mode = centroid == "exact" ? fuzzy::DefuzzMode::exact : fuzzy::DefuzzMode::sampled;
  const double points = r.number("points", 101,
                                 {.what = "Points of the sampled centroid over the output range.",
                                  .unit = "",
                                  .range = whole_within(2, 1e7),
                                  .enforce = "expected a whole number from 2 to 10000000"});
  eval.points = static_cast<std::size_t>(points);
  const std::string oor = r.string(
      "out_of_range", "clamp",
      {.what = "Inputs beyond a FIS variable's range: clamped to it, or evaluated as they are.",
       .choices = {"clamp", "as-is"}});
  if (oor != "clamp" && oor != "as-is")
    r.fail("out_of_range", "expected clamp or as-is, got " + excerpt(oor));
  eval.out_of_range = oor == "clamp" ? fuzzy::InputPolicy::clamp : fuzzy::InputPolicy::as_is;
  fis_path = (base / r.required_string("fis", {.what = "The .fis file, relative to the scenario."}))
                 .string();
}

FuzzySpec read_fuzzy_part(TableReader& r, const std::filesystem::path& base) {
  FuzzySpec c;
  read_eval(r, base, c.fis_path, c.eval);
  c.states_from = r.string(
      "states_from", "",
      {.what = "An lqr controller above this one: its design states (the plant's state and road "
               "in the design's coordinates with the Wk filter's states, or the LQG's estimate) "
               "follow the signals of inputs as the FIS's further inputs, unscaled "
               "(docs/fuzzy-control.md; ridelab fis from-lqr writes such a FIS).",
       .shown_default = "none"});
  if (r.has("states_from") && c.states_from.empty())
    r.fail("states_from", "expected the name of an lqr controller above this one, got \"\"");
  std::vector<std::string> choices;
  for (const control::SignalDescription& d : control::fuzzy_signals())
    choices.emplace_back(d.name);
  const std::vector<std::string> signals = r.strings(
      "inputs",
      c.states_from.empty() ? std::vector<std::string>{"deflection", "velocity", "acceleration"}
                            : std::vector<std::string>{},
      {.what = "The signal of each FIS input, in order (docs/fuzzy-control.md: what each is).",
       .choices = choices,
       .shown_default = "[\"deflection\", \"velocity\", \"acceleration\"]; [] with states_from"});
  c.mapping.inputs.clear();
  for (const auto& sig : signals)
    c.mapping.inputs.push_back(r.check([&] { return control::signal_from_string(sig); }, "inputs"));
  c.mapping.input_scale =
      r.numbers("input_scale", std::vector<double>(signals.size(), 1.0),
                {.what = "Factor on each signal before the FIS (one per input).",
                 .shown_default = "[1, ...] (one per input)"});
  c.mapping.output_scale = r.number(
      "output_scale", 1.0, {.what = "Factor on the FIS's output: the force in N.", .unit = ""});
  c.mapping.velocity_highpass_hz = r.number(
      "velocity_highpass_hz", 0.2,
      {.what = "The high pass of the velocity estimates (body_velocity_estimate, "
               "wheel_velocity_estimate): each accelerometer integrated as a / (s + 2 pi f).",
       .unit = "Hz",
       .range = noted(Range{0, 1e3, true, true}, "below controller_rate_hz / 10"),
       .enforce = "must be > 0 Hz and below 1000 Hz"});
  if (const toml::node* w = r.node(
          "mf_warp", "table",
          {.what = "{variable = exponent}: each input's terms warped x -> sign(x) |x|^p on its "
                   "range (p > 0).",
           .unit = ""},
          "{}")) {
    const toml::table* wt = w->as_table();
    if (!wt) r.fail(w, "mf_warp", "expected a table {variable = exponent, ...}");
    for (const auto& entry : *wt) {
      const auto e = entry.second.value<double>();
      if (!e || !(*e > 0) || !std::isfinite(*e))
        r.fail(&entry.second, "mf_warp",
               "the exponent of " + excerpt(entry.first.str()) + " must be a positive number");
      c.mf_warp.emplace_back(std::string(entry.first.str()), *e);
    }
  }
  return c;
}

using Base = const std::filesystem::path&;

ControllerParams read_passive(TableReader&, Base) {
  return PassiveSpec{};
}
ControllerParams read_pid_kind(TableReader& r, Base) {
  return PidSpec{read_pid(r)};
}
ControllerParams read_fuzzy(TableReader& r, Base base) {
  return read_fuzzy_part(r, base);
}
ControllerParams read_blend(TableReader& r, Base base) {
  BlendSpec c;
  c.fuzzy = read_fuzzy_part(r, base);
  c.pid = read_pid(r);
  if (r.has("weight") && (r.has("weight_small") || r.has("weight_large")))
    r.fail("weight", "give weight, or weight_small and weight_large");
  const Range share = detail::within(0, 1);
  const double w = r.number(
      "weight", 0.5,
      {.what = "w in u = w u_fuzzy + (1 - w) u_pid, at every deflection.", .range = share});
  c.weights.small = r.number("weight_small", w,
                             {.what = "w at zero deflection (instead of weight).",
                              .range = share,
                              .shown_default = "weight"});
  c.weights.large = r.number("weight_large", w,
                             {.what = "w from |deflection| = schedule_m on (instead of weight).",
                              .range = share,
                              .shown_default = "weight"});
  c.weights.schedule_m =
      r.number("schedule_m", c.weights.schedule_m,
               {.what = "Deflection over which w goes from weight_small to weight_large.",
                .range = above(0)});
  r.check([&] { c.weights.validate(); }, "",
          {{"weight_small", "weight"}, {"weight_large", "weight"}});
  return c;
}
ControllerParams read_fuzzy_pid(TableReader& r, Base base) {
  FuzzyPidSpec c;
  read_eval(r, base, c.fis_path, c.eval);
  c.pid = read_pid(r);
  auto& g = c.schedule;
  g.kp_range = r.number("kp_range", g.kp_range,
                        {.what = "How far the FIS moves kp: kp (1 + kp_range out_kp).",
                         .unit = "",
                         .range = at_least(0)});
  g.ki_range = r.number("ki_range", g.ki_range,
                        {.what = "How far the FIS moves ki: ki (1 + ki_range out_ki).",
                         .unit = "",
                         .range = at_least(0)});
  g.kd_range = r.number("kd_range", g.kd_range,
                        {.what = "How far the FIS moves kd: kd (1 + kd_range out_kd).",
                         .unit = "",
                         .range = at_least(0)});
  g.input_scale = r.numbers(
      "input_scale", g.input_scale,
      {.what = "Factors on e [m] and de/dt [m/s] before the FIS.", .range = noted("2 values")});
  r.check([&] { g.validate(); });
  return c;
}

ControllerParams read_fuzzy_c(TableReader& r, Base base) {
  FuzzyCSpec c;
  c.fuzzy = read_fuzzy_part(r, base);
  if (c.fuzzy.eval.out_of_range != fuzzy::InputPolicy::clamp)
    r.fail("out_of_range", "the generated code clamps every input to its range: expected clamp");
  const std::string scalar =
      r.string("scalar", "q15",
               {.what = "Arithmetic of the generated C (what a microcontroller would run).",
                .choices = {"double", "float", "q15", "q31"}});
  bool known = false;
  for (codegen::Scalar s : {codegen::Scalar::double_, codegen::Scalar::float_, codegen::Scalar::q15,
                            codegen::Scalar::q31})
    if (codegen::to_string(s) == scalar) {
      c.scalar = s;
      known = true;
    }
  if (!known) r.fail("scalar", "expected double, float, q15 or q31, got " + excerpt(scalar));
  const std::vector<double> grid = r.numbers(
      "table", {},
      {.what = "Grid points per FIS input of a lookup table in the generated C (none: the "
               "rules).",
       .unit = "",
       .range = whole_within(2, 1e7),
       .shown_default = "(no table)"});
  if (r.has("table")) {
    if (grid.empty()) r.fail("table", "expected one grid size per FIS input, got none");
    for (double n : grid) {
      if (!(n >= 2 && n <= 1e7 && n == std::floor(n)))
        r.fail("table",
               "expected whole numbers from 2 to 10000000 (grid points per FIS input), got " +
                   shown_number(n));
      c.table.push_back(static_cast<std::size_t>(n));
    }
  }
  return c;
}

ControllerParams read_skyhook(TableReader& r, Base) {
  SkyhookSpec c;
  auto& g = c.gains;
  g.sky_damping_N_s_per_m =
      r.required_number("sky_damping_N_s_per_m", "is required (0 for groundhook alone)",
                        {.what = "Damping to the sky on the body's velocity (0: groundhook alone).",
                         .range = at_least(0)});
  g.ground_damping_N_s_per_m =
      r.number("ground_damping_N_s_per_m", g.ground_damping_N_s_per_m,
               {.what = "Damping to the ground on the wheel's velocity.", .range = at_least(0)});
  g.passive_damping_N_s_per_m =
      r.number("passive_damping_N_s_per_m", g.passive_damping_N_s_per_m,
               {.what = "Damping on the suspension's relative velocity.", .range = at_least(0)});
  r.check([&] { g.validate(); });
  return c;
}
ControllerParams read_add(TableReader& r, Base) {
  AddSpec c;
  auto& g = c.gains;
  g.damping_min_N_s_per_m = r.required_number(
      "damping_min_N_s_per_m", {.what = "Damping when the law says soft.",
                                .range = noted(at_least(0), "at most damping_max_N_s_per_m")});
  g.damping_max_N_s_per_m = r.required_number(
      "damping_max_N_s_per_m", {.what = "Damping when the law says hard.", .range = above(0)});
  r.check([&] { g.validate(); });
  return c;
}

control::LqrSpec read_lqr_design(TableReader& r) {
  control::LqrSpec d;
  auto& w = d.weights;
  // defaults for a car corner: on the paper's car (class C, 72 km/h) about the frontier's design
  // at the passive car's travel (docs/baselines.md)
  w.q_accel = 1;
  w.q_travel = 500;
  w.q_tyre = 0;
  w.r_force = 2e-8;
  // the cost: the integral of q_accel a^2 + q_travel travel^2 + q_tyre tyre^2 + r_force u^2,
  // in SI units (control/h2.hpp); only the weights' ratios matter
  const char* q_note = "not all three 0";
  w.q_accel = r.number("q_accel", w.q_accel,
                       {.what = "Weight on the body acceleration^2 [(m/s^2)^2] in the LQR's cost.",
                        .unit = "",
                        .range = noted(at_least(0), q_note)});
  w.q_travel = r.number("q_travel", w.q_travel,
                        {.what = "Weight on the suspension travel^2 [m^2] in the cost.",
                         .unit = "",
                         .range = noted(at_least(0), q_note)});
  w.q_tyre = r.number("q_tyre", w.q_tyre,
                      {.what = "Weight on the tyre deflection^2 [m^2] in the cost.",
                       .unit = "",
                       .range = noted(at_least(0), q_note)});
  w.r_force = r.number(
      "r_force", w.r_force,
      {.what = "Penalty on the force^2 [N^2] in the cost (only the ratios of the weights matter).",
       .unit = "",
       .range = above(0)});
  const std::string weighting =
      r.string("weighting", "none",
               {.what = "Weight the acceleration with ISO 2631's Wk filter in the design, or not.",
                .choices = {"none", "wk"}});
  if (weighting != "none" && weighting != "wk")
    r.fail("weighting", "expected none or wk, got " + excerpt(weighting));
  w.wk = weighting == "wk";
  const std::string measure =
      r.string("measure", "full_state",
               {.what = "Every state measured, or a Kalman filter on deflection and accelerations.",
                .choices = {"full_state", "estimated"}});
  if (measure != "full_state" && measure != "estimated")
    r.fail("measure", "expected full_state or estimated, got " + excerpt(measure));
  d.estimated = measure == "estimated";
  if (d.estimated || r.describing()) {  // keys of measure = "estimated" only
    d.deflection_noise_m =
        r.number("deflection_noise_m", d.deflection_noise_m,
                 {.what = "RMS noise of the deflection sensor at the controller rate (measure = "
                          "\"estimated\" only).",
                  .range = above(0)});
    d.acceleration_noise_m_s2 =
        r.number("acceleration_noise_m_s2", d.acceleration_noise_m_s2,
                 {.what = "RMS noise of the accelerometers at the controller rate (measure = "
                          "\"estimated\" only).",
                  .range = above(0)});
    d.measure_wheel_acceleration =
        r.boolean("measure_wheel_acceleration", d.measure_wheel_acceleration,
                  {.what = "Measure the wheel's acceleration too (measure = \"estimated\" "
                           "only)."});
  } else {
    r.only_when({"deflection_noise_m", "acceleration_noise_m_s2", "measure_wheel_acceleration"},
                "measure = \"estimated\" (this controller's measure is \"" + measure + "\")");
  }
  r.check([&] { d.validate(); });
  return d;
}

ControllerParams read_lqr(TableReader& r, Base) {
  return LqrSpec{read_lqr_design(r)};
}

ControllerParams read_mpc(TableReader& r, Base) {
  MpcSpec c;
  c.design.design = read_lqr_design(r);
  c.design.horizon = static_cast<std::size_t>(
      r.number("horizon", 20,
               {.what = "The periods the controller plans its forces over (at the controller "
                        "rate); the LQR's cost-to-go ends it.",
                .unit = "",
                .range = whole_within(1, 200),
                .enforce = "expected a whole number from 1 to 200"}));
  r.check([&] { c.design.validate(); });
  return c;
}

// The mapping with the law whose design states it reads (states_from), designed for the run's
// plant as the lqr controller's own is.
control::FuzzyMapping mapping_for(const FuzzySpec& c, const BuildContext& ctx) {
  control::FuzzyMapping map = c.mapping;
  if (c.states_design) {
    const auto* plant = dynamic_cast<const model::MechanicalPlant*>(ctx.plant);
    if (!plant)
      throw std::invalid_argument(
          "a fuzzy controller on an LQR's design states (states_from) is "
          "built for a plant: build it with its BuildContext");
    map.design = control::design_lqr(*plant, *c.states_design, ctx.controller_rate_hz,
                                     ctx.road_intensity_m2_s3);
  }
  return map;
}

std::unique_ptr<control::Fuzzy> build_fuzzy(const FuzzySpec& c, const BuildContext& ctx) {
  auto engine = std::make_shared<const fuzzy::Engine>(warped_fis(c), c.eval);
  return std::make_unique<control::Fuzzy>(std::move(engine), mapping_for(c, ctx));
}

using Built = std::unique_ptr<control::Controller>;
Built build_passive(const ControllerParams&, const BuildContext&) {
  return std::make_unique<control::Passive>();
}
Built build_pid(const ControllerParams& p, const BuildContext&) {
  return std::make_unique<control::Pid>(std::get<PidSpec>(p).gains);
}
Built build_fuzzy_kind(const ControllerParams& p, const BuildContext& ctx) {
  return build_fuzzy(std::get<FuzzySpec>(p), ctx);
}
Built build_blend(const ControllerParams& p, const BuildContext& ctx) {
  const auto& c = std::get<BlendSpec>(p);
  return std::make_unique<control::Blend>(build_fuzzy(c.fuzzy, ctx),
                                          std::make_unique<control::Pid>(c.pid), c.weights);
}
Built build_fuzzy_pid(const ControllerParams& p, const BuildContext&) {
  const auto& c = std::get<FuzzyPidSpec>(p);
  auto engine = std::make_shared<const fuzzy::Engine>(fuzzy::read_fis_file(c.fis_path), c.eval);
  return std::make_unique<control::FuzzyPid>(std::move(engine), c.pid, c.schedule);
}

Built build_fuzzy_c(const ControllerParams& p, const BuildContext& ctx) {
  const auto& c = std::get<FuzzyCSpec>(p);
  codegen::CodegenOptions code;
  code.scalar = c.scalar;
  code.centroid = c.fuzzy.eval.mode;
  code.points = c.fuzzy.eval.points;
  code.table = c.table;
  return std::make_unique<control::FuzzyC>(warped_fis(c.fuzzy), code, mapping_for(c.fuzzy, ctx),
                                           c.fuzzy.fis_path);
}

Built build_skyhook(const ControllerParams& p, const BuildContext&) {
  return std::make_unique<control::Skyhook>(std::get<SkyhookSpec>(p).gains);
}
Built build_add(const ControllerParams& p, const BuildContext&) {
  return std::make_unique<control::Add>(std::get<AddSpec>(p).gains);
}
Built build_lqr(const ControllerParams& p, const BuildContext& ctx) {
  const auto* plant = dynamic_cast<const model::MechanicalPlant*>(ctx.plant);
  if (!plant)
    throw std::invalid_argument(
        "an lqr controller is designed for a plant: build it with its BuildContext");
  const control::LqrSpec& spec = std::get<LqrSpec>(p).design;
  // the law is the same for every actuator of a run: designed once per plant and spec
  std::shared_ptr<const control::LqrLaw> law = ctx.lqr_cache ? ctx.lqr_cache->lock() : nullptr;
  if (!law) {
    law = control::design_lqr(*plant, spec, ctx.controller_rate_hz, ctx.road_intensity_m2_s3);
    if (ctx.lqr_cache) *ctx.lqr_cache = law;
  }
  return std::make_unique<control::Lqr>(law, ctx.actuator);
}

// The constraints an mpc controller plans with: the run's actuator's limits.
control::MpcLimits mpc_limits(const control::ActuatorSpec* a) {
  control::MpcLimits l;
  if (!a) return l;
  if (const auto* i = a->get_if<control::IdealActuatorSpec>()) {
    l.time_constant_s = i->time_constant_s;
    l.max_force_N = i->max_force_N;
    l.rate_limit_N_per_s = i->rate_limit_N_per_s;
  } else if (const auto* d = a->get_if<control::SemiActiveSpec>()) {
    l.damping_min_N_s_per_m = d->damping_min_N_s_per_m;
    l.damping_max_N_s_per_m = d->damping_max_N_s_per_m;
  } else {
    throw FieldError("kind",
                     "an mpc controller plans with an ideal actuator's or a semi-active "
                     "damper's limits; the scenario's [actuator] is a " +
                         a->name() + ", whose limits it does not know");
  }
  return l;
}

Built build_mpc(const ControllerParams& p, const BuildContext& ctx) {
  const auto* plant = dynamic_cast<const model::MechanicalPlant*>(ctx.plant);
  if (!plant)
    throw std::invalid_argument(
        "an mpc controller is designed for a plant: build it with its BuildContext");
  // the law is the same for every actuator of a run: designed once per plant and spec
  std::shared_ptr<const control::MpcLaw> law = ctx.mpc_cache ? ctx.mpc_cache->lock() : nullptr;
  if (!law) {
    law = control::design_mpc(*plant, std::get<MpcSpec>(p).design, mpc_limits(ctx.actuator_spec),
                              ctx.controller_rate_hz, ctx.road_intensity_m2_s3);
    if (ctx.mpc_cache) *ctx.mpc_cache = law;
  }
  return std::make_unique<control::Mpc>(law, ctx.actuator);
}

struct ControllerKindEntry {
  const char* name;
  ControllerParams (*read)(TableReader&, Base);
  Built (*build)(const ControllerParams&, const BuildContext&);
};

// In ControllerParams' order (checked below and at first use).
constexpr ControllerKindEntry kKinds[] = {
    {"passive", read_passive, build_passive},
    {"pid", read_pid_kind, build_pid},
    {"fuzzy", read_fuzzy, build_fuzzy_kind},
    {"blend", read_blend, build_blend},
    {"fuzzy_pid", read_fuzzy_pid, build_fuzzy_pid},
    {"skyhook", read_skyhook, build_skyhook},
    {"add", read_add, build_add},
    {"lqr", read_lqr, build_lqr},
    {"fuzzy_c", read_fuzzy_c, build_fuzzy_c},
    {"mpc", read_mpc, build_mpc},
};

const KindNames<ControllerParams>& names() {
  static const KindNames<ControllerParams> n(kKinds);
  return n;
}

}  // namespace

const std::vector<std::string>& controller_kinds() {
  return names().names();
}

std::string kind_name(ControllerKind k) {
  return kKinds[static_cast<std::size_t>(k)].name;
}

std::string fis_path(const ControllerSpec& spec) {
  if (const auto* f = std::get_if<FuzzySpec>(&spec.params)) return f->fis_path;
  if (const auto* b = std::get_if<BlendSpec>(&spec.params)) return b->fuzzy.fis_path;
  if (const auto* g = std::get_if<FuzzyPidSpec>(&spec.params)) return g->fis_path;
  if (const auto* c = std::get_if<FuzzyCSpec>(&spec.params)) return c->fuzzy.fis_path;
  return "";
}

const FuzzySpec* fuzzy_part(const ControllerSpec& c) {
  if (const auto* f = std::get_if<FuzzySpec>(&c.params)) return f;
  if (const auto* b = std::get_if<BlendSpec>(&c.params)) return &b->fuzzy;
  if (const auto* f = std::get_if<FuzzyCSpec>(&c.params)) return &f->fuzzy;
  return nullptr;
}
FuzzySpec* fuzzy_part(ControllerSpec& c) {
  return const_cast<FuzzySpec*>(fuzzy_part(std::as_const(c)));
}

const std::vector<double>* input_scale(const ControllerSpec& spec) {
  if (const auto* f = std::get_if<FuzzySpec>(&spec.params)) return &f->mapping.input_scale;
  if (const auto* b = std::get_if<BlendSpec>(&spec.params)) return &b->fuzzy.mapping.input_scale;
  if (const auto* g = std::get_if<FuzzyPidSpec>(&spec.params)) return &g->schedule.input_scale;
  if (const auto* c = std::get_if<FuzzyCSpec>(&spec.params)) return &c->fuzzy.mapping.input_scale;
  return nullptr;
}

fuzzy::Fis warped_fis(const FuzzySpec& c) {
  fuzzy::Fis fis = fuzzy::read_fis_file(c.fis_path);
  if (c.mf_warp.empty()) return fis;
  fuzzy::FisSpec spec = fis.spec();
  for (const auto& warp : c.mf_warp) {
    const std::string& name = warp.first;
    auto it = std::find_if(spec.inputs.begin(), spec.inputs.end(),
                           [&](const fuzzy::Variable& v) { return v.name == name; });
    if (it == spec.inputs.end()) {
      std::string names;
      for (const auto& v : spec.inputs)
        names += (names.empty() ? "" : ", ") + excerpt(v.name);
      throw FieldError("mf_warp", "no input variable " + excerpt(name) + " in " + c.fis_path +
                                      "; its inputs are " + names);
    }
    // on the range mapped to [-1, 1]: x -> sign(x) |x|^p, monotone, ends and centre fixed
    const double mid = 0.5 * (it->min + it->max), half = 0.5 * (it->max - it->min);
    const double exponent = warp.second;
    for (auto& term : it->terms)
      for (double& x : term.params) {
        const double u = (x - mid) / half;
        const double w = std::copysign(std::pow(std::fabs(u), exponent), u);
        x = mid + half * w;
      }
  }
  return fuzzy::Fis(std::move(spec));
}

std::unique_ptr<control::Controller> make_controller(const ControllerSpec& c,
                                                     const BuildContext& context) {
  return kKinds[c.params.index()].build(c.params, context);
}

double design_road_intensity(const road::Profile& road, double speed_m_per_s) {
  if (const auto* iso = std::get_if<road::Iso8608Road>(&road); iso && iso->profile)
    return control::h2::iso8608_velocity_intensity(
        road::iso8608_gd_n0(iso->profile->spec().road_class), iso->speed_m_per_s);
  return control::h2::iso8608_velocity_intensity(road::iso8608_gd_n0('C'),
                                                 speed_m_per_s > 0 ? speed_m_per_s : 20.0);
}

namespace detail {

ControllerParams read_controller(TableReader& r, const std::string& kind,
                                 const std::filesystem::path& base) {
  for (std::size_t i = 0; i < std::size(kKinds); ++i)
    if (kind == kKinds[i].name) {
      ControllerParams p = kKinds[i].read(r, base);
      if (p.index() != i) {  // an internal invariant: the table is in ControllerParams' order
        std::fprintf(stderr, "ridelab: controller kind '%s' out of order\n", kKinds[i].name);
        std::abort();
      }
      return p;
    }
  r.fail("kind", excerpt(kind) + " is not a controller kind; expected " +
                     detail::listed(controller_kinds()));
}

}  // namespace detail
}  // namespace ridelab::scenario
