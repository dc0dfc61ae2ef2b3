#include "ridelab/scenario/physical_fis.hpp"

#include <stdexcept>

#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/fuzzy/scale.hpp"

namespace ridelab::scenario {

std::string signal_unit(control::Signal s) {
  return control::describe(s).unit;
}

const ControllerSpec* find_controller(const Scenario& s, std::string_view name) {
  for (const auto& c : s.controllers)
    if (c.name == name) return &c;
  return nullptr;
}

std::string controller_names(const Scenario& s) {
  std::string names;
  for (const auto& c : s.controllers)
    names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

const ControllerSpec& controller_named(const Scenario& s, const std::string& name) {
  if (const ControllerSpec* c = find_controller(s, name)) return *c;
  throw std::invalid_argument(s.path + " has no such controller; it has " + controller_names(s));
}

namespace {

[[noreturn]] void no_fis(const ControllerSpec& c) {
  throw std::invalid_argument("controller '" + c.name + "' is a " + kind_name(c.kind()) +
                              " controller: only fuzzy, blend, fuzzy_c and fuzzy_pid ones have "
                              "a FIS");
}

PhysicalFis of_fuzzy(const FuzzySpec& f, const std::string& name, const std::string& kind) {
  const fuzzy::Fis warped = warped_fis(f);
  const std::vector<double> out = {f.mapping.output_scale};
  // an LQR's design states (states_from) follow the signals, unscaled
  std::vector<double> scale = f.mapping.input_scale;
  if (!f.states_from.empty()) scale.resize(warped.inputs().size(), 1.0);
  PhysicalFis p{fuzzy::scaled_fis(warped, scale, out), f.eval, {}, {"N"}, {}, ""};
  std::string ins;
  for (const auto s : f.mapping.inputs) {
    p.input_units.push_back(signal_unit(s));
    p.input_signals.push_back(control::to_string(s));
    ins += (ins.empty() ? "" : ", ") + control::to_string(s) + " [" + signal_unit(s) + "]";
  }
  if (!f.states_from.empty()) {
    for (std::size_t i = f.mapping.inputs.size(); i < warped.inputs().size(); ++i) {
      p.input_units.emplace_back("");
      p.input_signals.push_back("design state " + warped.inputs()[i].name);
    }
    ins += (ins.empty() ? "" : ", ") + std::string("the design states of '") + f.states_from + "'";
  }
  p.what = kind + " controller '" + name + "' (" + f.fis_path +
           (f.mf_warp.empty() ? "" : ", mf_warp applied") + ", input_scale and output_scale " +
           "folded in): inputs " + ins + "; output the force [N]" +
           (kind == "blend" ? " of its fuzzy part, before the blend with its PID" : "");
  return p;
}

}  // namespace

ControllerFis controller_fis(const ControllerSpec& c) {
  if (const FuzzySpec* f = fuzzy_part(c)) return {warped_fis(*f), f->eval};
  if (const auto* f = std::get_if<FuzzyPidSpec>(&c.params))
    return {fuzzy::read_fis_file(f->fis_path), f->eval};
  no_fis(c);
}

PhysicalFis physical_fis(const ControllerSpec& c) {
  switch (c.kind()) {
    case ControllerKind::fuzzy:
      return of_fuzzy(std::get<FuzzySpec>(c.params), c.name, "fuzzy");
    case ControllerKind::blend:
      return of_fuzzy(std::get<BlendSpec>(c.params).fuzzy, c.name, "blend");
    case ControllerKind::fuzzy_c:
      return of_fuzzy(std::get<FuzzyCSpec>(c.params).fuzzy, c.name, "fuzzy_c");
    case ControllerKind::fuzzy_pid: {
      const auto& f = std::get<FuzzyPidSpec>(c.params);
      const fuzzy::Fis fis = fuzzy::read_fis_file(f.fis_path);
      // e = -deflection and de/dt = -velocity (control/hybrid.cpp), times input_scale; the
      // outputs d give K = k (1 + range d) = k range d + k
      const std::vector<double> in = {-f.schedule.input_scale[0], -f.schedule.input_scale[1]};
      const double g[3] = {f.pid.kp, f.pid.ki, f.pid.kd};
      const double r[3] = {f.schedule.kp_range, f.schedule.ki_range, f.schedule.kd_range};
      const char* names[3] = {"kp", "ki", "kd"};
      std::vector<double> k, b;
      for (int j = 0; j < 3; ++j) {
        if (g[j] * r[j] == 0)
          throw std::invalid_argument(std::string("fuzzy_pid controller '") + c.name +
                                      "': " + names[j] + " = " + std::to_string(g[j]) + " with " +
                                      names[j] + "_range = " + std::to_string(r[j]) +
                                      ": the schedule does not move that gain, so its output "
                                      "cannot be given in the gain's units");
        k.push_back(g[j] * r[j]);
        b.push_back(g[j]);
      }
      PhysicalFis p{
          fuzzy::scaled_fis(fis, in, k, b), f.eval, {"m", "m/s"}, {"N/m", "N/(m s)", "N s/m"},
          {"deflection", "velocity"},       ""};
      p.what = "fuzzy_pid controller '" + c.name + "' (" + f.fis_path +
               ", input_scale and the gain ranges folded in): inputs deflection [m], velocity "
               "[m/s]; outputs the scheduled gains Kp [N/m], Ki [N/(m s)], Kd [N s/m]";
      return p;
    }
    default:
      no_fis(c);
  }
}

}  // namespace ridelab::scenario
