#include "ridelab/report/transmissibility.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ridelab/model/vehicle.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/scenario/run.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;

std::string exact_refusal(const scenario::Scenario& s, const scenario::ControllerSpec& c) {
  using scenario::ControllerKind;
  const std::string who = "the " + scenario::kind_name(c.kind()) + " controller \"" + c.name + "\"";
  if (c.kind() != ControllerKind::passive && c.kind() != ControllerKind::pid)
    return who + " is not linear";
  if (c.kind() == ControllerKind::pid) {
    const control::PidGains& g = std::get<scenario::PidSpec>(c.params).gains;
    if (g.derivative_filter_hz != 0) return who + " filters its derivative";
    if (std::isfinite(g.output_limit_N)) return who + " limits its output";
  }
  // any controller, the passive one too: a damper, a stack or an MR damper acts on the car
  // even when nothing is demanded of it
  if (!s.actuator.ideal())
    return s.actuator.get_if<control::IdealActuatorSpec>()
               ? "the actuator is not ideal (lag, rate limit or saturation)"
               : "the actuator is a " + s.actuator.name() + " one, not an ideal force source";
  return "";
}

std::string exact_note(const scenario::Scenario& s) {
  const auto* qc = std::get_if<model::QuarterCarCargoParams>(&s.vehicle);
  const auto* hc = std::get_if<model::HalfCarParams>(&s.vehicle);
  const bool unrestrained =
      (qc && !qc->cargo.restrained) || (hc && hc->cargo && !hc->cargo->restrained);
  return unrestrained ? "unrestrained cargo: taken in contact with its packaging (the linear "
                        "model, valid while the cargo never lifts off)"
                      : "";
}

scenario::ControllerSpec default_response_controller(const scenario::Scenario& s) {
  for (const auto& c : s.controllers)
    if (c.name == "passive" && c.kind() == scenario::ControllerKind::passive) return c;
  for (const auto& c : s.controllers)
    if (c.kind() == scenario::ControllerKind::passive) return c;
  return {"passive", scenario::PassiveSpec{}};
}

std::vector<model::FrequencyResponse> scenario_responses(
    const scenario::Scenario& s, const scenario::ControllerSpec& c,
    std::span<const std::string> signals, std::span<const double> frequency_hz,
    ResponseMethod method, const sim::SineDwellConfig& dwell, const sim::DwellProgress& progress) {
  scenario::SystemRun run;
  if (method == ResponseMethod::sine)
    run = scenario::prepare_run(s, c);
  else
    run.plant = model::make_plant(s.vehicle);
  const model::Plant& plant = *run.plant;
  std::vector<std::size_t> index;
  for (const std::string& signal : signals) {
    index.push_back(plant.signal_index(signal));
    if (index.back() < plant.signals().size()) continue;
    std::string list;
    for (const auto& si : plant.signals())
      list += (list.empty() ? "" : ", ") + si.name;
    throw UnknownSignal("no signal \"" + signal + "\" in the " + plant.kind() +
                        " (signals: " + list + ")");
  }
  if (method == ResponseMethod::exact) {
    if (const std::string why = exact_refusal(s, c); !why.empty()) throw NoExactResponse(why);
    std::optional<model::PidLaw> law;
    if (c.kind() == scenario::ControllerKind::pid) {
      const control::PidGains& g = std::get<scenario::PidSpec>(c.params).gains;
      law = model::PidLaw{g.kp, g.ki, g.kd};
    }
    std::vector<model::FrequencyResponse> out;
    for (const std::size_t i : index)
      out.push_back(model::frequency_response(plant, i, s.road_speed_m_per_s, frequency_hz, law));
    return out;
  }
  std::vector<control::Controller*> per_actuator;
  for (auto& k : run.controllers)
    per_actuator.push_back(k.get());
  return sim::sine_dwell(plant, index, s.road_speed_m_per_s, per_actuator, s.actuator, s.sim,
                         frequency_hz, dwell, progress);
}

model::FrequencyResponse scenario_response(const scenario::Scenario& s,
                                           const scenario::ControllerSpec& c,
                                           const std::string& signal,
                                           std::span<const double> frequency_hz,
                                           ResponseMethod method, const sim::SineDwellConfig& dwell,
                                           const sim::DwellProgress& progress) {
  const std::string one[] = {signal};
  return std::move(scenario_responses(s, c, one, frequency_hz, method, dwell, progress).front());
}

std::vector<Figure> transmissibility_figures(const scenario::Scenario& s, const std::string& dir_s,
                                             const TransmissibilityOptions& opt) {
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  const auto plant = model::make_plant(s.vehicle);
  const auto& info = plant->signals();
  std::vector<std::size_t> signals = {plant->floor_acceleration()};
  if (plant->cargo().present) signals.push_back(plant->cargo().acceleration);
  signals.push_back(plant->corners().front().deflection);
  signals.push_back(plant->corners().front().tyre_force);

  std::vector<scenario::ControllerSpec> controllers = s.controllers;
  if (controllers.empty()) controllers.push_back(default_response_controller(s));
  const std::vector<double> exact_f =
      model::log_frequencies(opt.from_hz, opt.to_hz, opt.exact_points);
  const std::vector<double> sine_f =
      model::log_frequencies(opt.from_hz, opt.to_hz, opt.sine_points);
  std::vector<bool> exact;
  bool any_sine = false;
  for (const auto& c : controllers) {
    exact.push_back(exact_refusal(s, c).empty());
    any_sine = any_sine || !exact.back();
  }
  // every row: the exact grid and, when a controller is measured, the sine grid as well
  std::vector<double> rows = exact_f;
  if (any_sine) rows.insert(rows.end(), sine_f.begin(), sine_f.end());
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());

  std::vector<std::string> names;
  for (const std::size_t sig : signals)
    names.push_back(info[sig].name);
  // mag[controller][signal][row], NaN where not measured
  std::vector<std::vector<std::vector<double>>> mag(
      controllers.size(), std::vector<std::vector<double>>(
                              signals.size(), std::vector<double>(rows.size(), std::nan(""))));
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const std::vector<double>& f = exact[i] ? rows : sine_f;
    const auto rs =
        scenario_responses(s, controllers[i], names, f,
                           exact[i] ? ResponseMethod::exact : ResponseMethod::sine, opt.dwell);
    for (std::size_t j = 0; j < signals.size(); ++j)
      for (std::size_t k = 0; k < f.size(); ++k) {
        const auto at = std::lower_bound(rows.begin(), rows.end(), f[k]) - rows.begin();
        mag[i][j][static_cast<std::size_t>(at)] = rs[j].magnitude[k];
      }
  }
  std::vector<Figure> figs;
  for (std::size_t j = 0; j < signals.size(); ++j) {
    const model::SignalInfo& si = info[signals[j]];
    Figure fig;
    fig.name = "transmissibility_" + si.name;
    fig.title = "Transmissibility: " + si.label + " per metre of road";
    fig.caption = "|" + si.label + " / road height| [" + si.unit +
                  "/m] against frequency; lines exact (state space), points measured by sine "
                  "dwells of " +
                  csv_number(opt.dwell.amplitude_m) + " m";
    {
      std::ofstream dat(dir / (fig.name + ".dat"));
      dat << "# frequency_hz";
      for (const auto& c : controllers)
        dat << "," << c.name;
      dat << "\n";
      for (std::size_t k = 0; k < rows.size(); ++k) {
        dat << csv_number(rows[k]);
        for (std::size_t i = 0; i < controllers.size(); ++i)
          dat << "," << (std::isnan(mag[i][j][k]) ? std::string("nan") : csv_number(mag[i][j][k]));
        dat << "\n";
      }
      if (!dat) throw std::runtime_error((dir / (fig.name + ".dat")).string() + ": cannot write");
    }
    std::ostringstream gp;
    gp << "set title " << gnuplot::quote(fig.title) << "\nset xlabel 'frequency [Hz]'\n"
       << "set ylabel " << gnuplot::quote("|H| [" + si.unit + "/m]")
       << "\nset logscale xy\nset grid xtics ytics mxtics mytics\nset key top right\n"
       << "set datafile separator ','\nplot ";
    for (std::size_t i = 0; i < controllers.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "'" << fig.name << ".dat' using 1:" << i + 2
         << (exact[i] ? " with lines lw 2" : " with points pt 7 ps 0.8") << " title "
         << gnuplot::quote(controllers[i].name + (exact[i] ? "" : " (sine dwells)"));
    gp << "\n";
    figs.push_back(gnuplot::run(dir, fig, gnuplot::terminal_block(fig.name, gp.str())));
  }
  return figs;
}

nlohmann::ordered_json modes_json(const scenario::Scenario& s) {
  const model::MechanicalModel mm = model::mechanical_model(s.vehicle);
  nlohmann::ordered_json j;
  j["model"] = model::kind_name(s.vehicle);
  if (const std::string note = exact_note(s); !note.empty()) j["note"] = note;
  j["modes"] = nlohmann::ordered_json::array();
  for (const model::Mode& m : model::modes(mm)) {
    nlohmann::ordered_json o;
    o["frequency_hz"] = m.frequency_hz;
    o["damped_frequency_hz"] = m.damped_frequency_hz;
    o["damping_ratio"] = std::isfinite(m.damping_ratio) ? nlohmann::ordered_json(m.damping_ratio)
                                                        : nlohmann::ordered_json();  // rigid
    o["shape"] = m.shape;
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    for (const auto& [dof, share] : m.participation)
      p[dof] = share;
    o["participation"] = p;
    j["modes"].push_back(o);
  }
  return j;
}

}  // namespace ridelab::report
