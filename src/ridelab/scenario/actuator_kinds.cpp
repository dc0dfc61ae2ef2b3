// The actuator kinds' readers: each kind's own keys of [actuator] into its own spec, one
// overload of read() per alternative of control::ActuatorKind (a kind without one does not
// compile); names from control::actuator_kinds() (control/actuator_spec.hpp).
#include <array>
#include <utility>
#include <variant>

#include "ridelab/scenario/kinds.hpp"

namespace ridelab::scenario::detail {
namespace {

Doc lag() {
  return {.what = "First-order lag of the force behind the demand (0: none).",
          .range = at_least(0)};
}

void read(TableReader& r, control::IdealActuatorSpec& a) {
  a.time_constant_s = r.number("time_constant_s", a.time_constant_s, lag());
  a.rate_limit_N_per_s = r.number(
      "rate_limit_N_per_s", a.rate_limit_N_per_s,
      {.what = "Largest rate of change of the force.", .range = noted(above(0), "inf: none")});
  a.max_force_N =
      r.number("max_force_N", a.max_force_N,
               {.what = "Largest force either way.", .range = noted(above(0), "inf: none")});
}

void read(TableReader& r, control::SemiActiveSpec& a) {
  a.damping_min_N_s_per_m = r.required_number(
      "damping_min_N_s_per_m", {.what = "Lowest damping of the variable damper.",
                                .range = noted(at_least(0), "at most damping_max_N_s_per_m")});
  a.damping_max_N_s_per_m =
      r.required_number("damping_max_N_s_per_m",
                        {.what = "Highest damping of the variable damper.", .range = above(0)});
  a.time_constant_s = r.number("time_constant_s", a.time_constant_s, lag());
}

// one of `names` (the first when absent), by index
template <typename E>
E choice(TableReader& r, const std::string& key, const std::vector<std::string>& names,
         const char* what) {
  const std::string v = r.string(key, names.front(), {.what = what, .choices = names});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == v) return static_cast<E>(i);
  r.fail(key, excerpt(v) + " is not one of " + listed(names));
}

void read(TableReader& r, control::PiezoSpec& p) {
  p.blocked_force_N = r.required_number(
      "blocked_force_N", "is required: the stack's blocked force [N]",
      {.what = "The stack's force at zero stroke (datasheet, over the voltage range).",
       .range = above(0)});
  p.free_stroke_m = r.required_number(
      "free_stroke_m", "is required: the stack's free stroke [m]",
      {.what = "The stack's stroke at zero force (datasheet, over the voltage range).",
       .range = above(0)});
  p.amplification =
      r.number("amplification", p.amplification,
               {.what = "Lever ratio a: stroke times a, force divided by a (1: none).",
                .unit = "",
                .range = above(0)});
  p.capacitance_F = r.required_number("capacitance_F", "is required: the stack's capacitance [F]",
                                      {.what = "The stack's capacitance.", .range = above(0)});
  p.max_voltage_V =
      r.required_number("max_voltage_V", "is required: the top of the stack's voltage range [V]",
                        {.what = "Top of the stack's voltage range.", .range = above(0)});
  p.min_voltage_V =
      r.number("min_voltage_V", p.min_voltage_V,
               {.what = "Bottom of the stack's voltage range.", .range = noted("< max_voltage_V")});
  p.bias_voltage_V = r.number("bias_voltage_V", p.bias_voltage_V,
                              {.what = "Rest voltage (no force at zero stroke).",
                               .range = noted("within [min_voltage_V, max_voltage_V]"),
                               .shown_default = "(the middle of the range)"});
  if (r.has("bias_voltage_V") && !std::isfinite(p.bias_voltage_V))
    r.fail("bias_voltage_V", "must be a finite number, got " + shown_number(p.bias_voltage_V));
  p.max_current_A = r.required_number(
      "max_current_A", "is required: the amplifier's current limit [A]",
      {.what = "The amplifier's current limit (with the capacitance, the slew rate).",
       .range = above(0)});
  p.preload_N =
      r.number("preload_N", p.preload_N,
               {.what = "Compressive load the mounting holds the stack under at rest.",
                .range = noted(at_least(0), "at most blocked_force_N"),
                .shown_default = "(the blocked force at the bias voltage: 50 % at the middle)"});
  p.tensile_limit_N = r.number("tensile_limit_N", p.tensile_limit_N,
                               {.what = "Tension the stack bears (its load below -this: overload).",
                                .range = at_least(0),
                                .shown_default = "(10 % of blocked_force_N)"});
  // NaN stands for the default: a NaN given is refused, not taken for it
  const auto finite = [&r](const char* key, double v) {
    if (r.has(key) && !std::isfinite(v))
      r.fail(key, "must be a finite number, got " + shown_number(v));
  };
  finite("preload_N", p.preload_N);
  finite("tensile_limit_N", p.tensile_limit_N);
  p.mounting = choice<control::PiezoMounting>(
      r, "mounting", control::piezo_mountings(),
      "The stack drives the body directly, or through a spring in series.");
  const Doc spring{.what = "Rate of the spring in series with the stack.",
                   .range = above(0),
                   .required_when = "mounting = \"series_spring\""};
  if (p.mounting == control::PiezoMounting::series_spring)
    p.spring_rate_N_per_m = r.required_number(
        "spring_rate_N_per_m",
        "is required with mounting = \"series_spring\": the spring's rate [N/m]", spring);
  else
    p.spring_rate_N_per_m = r.number("spring_rate_N_per_m", p.spring_rate_N_per_m, spring);
  p.hysteresis = choice<control::PiezoHysteresis>(
      r, "hysteresis", control::piezo_hysteresis_models(),
      "Hysteresis of the stack: none, or Bouc-Wen on the voltage.");
  const char* bouc_wen = "hysteresis = \"bouc_wen\"";
  const Doc alpha{.what =
                      "Bouc-Wen alpha: dh/dt = alpha dV/dt - beta |dV/dt| h |h|^(n-1) - "
                      "gamma dV/dt |h|^n.",
                  .unit = "",
                  .range = Range{0, 10, true},
                  .required_when = bouc_wen};
  const Doc beta{.what = "Bouc-Wen beta.",
                 .unit = "V^-n",
                 .range = noted("beta + gamma > 0"),
                 .required_when = bouc_wen};
  const Doc gamma{.what = "Bouc-Wen gamma.",
                  .unit = "V^-n",
                  .range = noted("beta + gamma > 0"),
                  .required_when = bouc_wen};
  const Doc n{.what = "Bouc-Wen exponent n (only with hysteresis = \"bouc_wen\").",
              .unit = "",
              .range = within(1, 10)};
  if (p.hysteresis == control::PiezoHysteresis::bouc_wen) {
    const char* why =
        "is required with hysteresis = \"bouc_wen\" (dh/dt = alpha dV/dt - beta "
        "|dV/dt| h |h|^(n-1) - gamma dV/dt |h|^n)";
    p.hysteresis_alpha = r.required_number("hysteresis_alpha", why, alpha);
    p.hysteresis_beta = r.required_number("hysteresis_beta", why, beta);
    p.hysteresis_gamma = r.required_number("hysteresis_gamma", why, gamma);
    p.hysteresis_n = r.number("hysteresis_n", p.hysteresis_n, n);
  } else {
    p.hysteresis_alpha = r.number("hysteresis_alpha", p.hysteresis_alpha, alpha);
    p.hysteresis_beta = r.number("hysteresis_beta", p.hysteresis_beta, beta);
    p.hysteresis_gamma = r.number("hysteresis_gamma", p.hysteresis_gamma, gamma);
    p.hysteresis_n = r.number("hysteresis_n", p.hysteresis_n, n);
  }
}

void read(TableReader& r, control::MrDamperSpec& m) {
  for (const control::MrKey& k : control::mr_damper_keys())
    m.*k.field = r.number(k.key, m.*k.field, {.what = k.what, .unit = k.unit, .range = [&] {
                                                Range range{k.lo, k.hi, k.lo_open};
                                                range.note = k.note;
                                                return range;
                                              }()});
  // the published beta and gamma are per m^2, for n = 2: another n needs its own
  if (m.n != control::MrDamperSpec{}.n && m.n >= 1 && m.n <= 10)
    for (const char* key : {"gamma_per_m2", "beta_per_m2"})
      if (!r.has(key))
        r.fail("n", std::string("= ") + shown_number(m.n) + " needs its own " + key +
                        " (the default is Spencer et al.'s for n = 2, in 1/m^2; for n it is in "
                        "1/m^n)");
  const std::string tracking =
      r.string("tracking", "clipped_optimal",
               {.what = "How the voltage follows the demanded force: on or off, Dyke et al. 1996.",
                .choices = {"clipped_optimal"}});
  if (tracking != "clipped_optimal")
    r.fail("tracking", excerpt(tracking) +
                           " is not a tracking law; expected \"clipped_optimal\" "
                           "(Dyke et al. 1996)");
}

using Reader = control::ActuatorKind (*)(TableReader&);

// The kind's spec from its defaults and its own keys.
template <class K>
control::ActuatorKind read_kind(TableReader& r) {
  K k;
  read(r, k);
  return k;
}

template <std::size_t... I>
constexpr std::array<Reader, sizeof...(I)> readers(std::index_sequence<I...>) {
  return {read_kind<std::variant_alternative_t<I, control::ActuatorKind>>...};
}
// In control::ActuatorKind's order, as control::actuator_kinds() names them.
constexpr auto kReaders =
    readers(std::make_index_sequence<std::variant_size_v<control::ActuatorKind>>{});

}  // namespace

control::ActuatorSpec read_actuator(TableReader& r) {
  const std::vector<std::string>& names = control::actuator_kinds();
  const std::string kind =
      r.string("kind", names.front(), {.what = "The actuator.", .choices = names});
  std::size_t i = 0;
  while (i < names.size() && names[i] != kind)
    ++i;
  if (i == names.size())
    r.fail("kind", excerpt(kind) + " is not an actuator kind; expected " + listed(names));
  const control::ActuatorSpec a = kReaders[i](r);
  r.check([&] { a.validate(); });
  return a;
}

}  // namespace ridelab::scenario::detail
