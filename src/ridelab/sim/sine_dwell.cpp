#include "ridelab/sim/sine_dwell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/sim/trace.hpp"

namespace ridelab::sim {

double settle_time_s(const model::Plant& plant, double frequency_hz, const SineDwellConfig& d) {
  const model::MechanicalModel* lin = plant.linear();
  if (!lin)
    if (const auto* mp = dynamic_cast<const model::MechanicalPlant*>(&plant))
      lin = &mp->in_contact_model();
  double slowest = d.max_settle_s;
  if (lin) {
    const double sigma = model::slowest_decay_per_s(*lin);  // [1/s]
    if (sigma > 0) slowest = std::min(d.max_settle_s, std::log(1 / d.settle_decay) / sigma);
  }
  return std::max({d.min_settle_s, d.settle_periods / frequency_hz, slowest});
}

std::vector<model::FrequencyResponse> sine_dwell(
    const model::Plant& plant, std::span<const std::size_t> signals, double speed_m_per_s,
    std::span<control::Controller* const> controllers, const control::ActuatorSpec& actuator,
    const SimConfig& config, std::span<const double> frequency_hz, const SineDwellConfig& dwell,
    const DwellProgress& progress) {
  for (const std::size_t signal : signals)
    if (signal >= plant.signals().size())
      throw std::invalid_argument("sine_dwell: no signal " + std::to_string(signal));
  if (!(dwell.amplitude_m > 0))
    throw std::invalid_argument("sine_dwell: the amplitude must be positive");
  const double fs = config.controller_rate_hz;
  std::vector<model::FrequencyResponse> out(signals.size());
  Trace trace;
  for (std::size_t i = 0; i < frequency_hz.size(); ++i) {
    const double f = frequency_hz[i];
    if (!(f > 0) || !(f <= fs / 4))
      throw std::invalid_argument("sine_dwell: " + shown_number(f) +
                                  " Hz is not within (0, controller rate / 4]");
    const auto k0 = static_cast<std::size_t>(std::ceil(settle_time_s(plant, f, dwell) * fs));
    const double periods =
        std::max(static_cast<double>(dwell.measure_periods), std::ceil(dwell.min_measure_s * f));
    const auto n = static_cast<std::size_t>(std::llround(periods * fs / f));
    SimConfig cfg = config;
    cfg.duration_s = static_cast<double>(k0 + n) / fs;
    const road::Profile road = road::Sine{dwell.amplitude_m, f, 0.0};
    simulate_into(trace, plant, {&road, speed_m_per_s}, controllers, actuator, cfg);
    const double w = 2 * std::numbers::pi * f;
    for (std::size_t j = 0; j < signals.size(); ++j) {
      const std::vector<double>& y = trace.column(signals[j] + 1);
      if (y.size() < k0 + n) throw std::logic_error("sine_dwell: the trace is too short");
      double a = 0, b = 0;
      for (std::size_t k = k0; k < k0 + n; ++k) {
        const double t = static_cast<double>(k) / fs;
        a += y[k] * std::sin(w * t);
        b += y[k] * std::cos(w * t);
      }
      a *= 2.0 / static_cast<double>(n);
      b *= 2.0 / static_cast<double>(n);
      out[j].frequency_hz.push_back(f);
      out[j].magnitude.push_back(std::hypot(a, b) / dwell.amplitude_m);
      out[j].phase_deg.push_back(std::atan2(b, a) * 180 / std::numbers::pi);
    }
    if (progress) progress(i + 1, frequency_hz.size());
  }
  for (auto& r : out)
    model::unwrap_degrees(r.phase_deg);
  return out;
}

model::FrequencyResponse sine_dwell(const model::Plant& plant, std::size_t signal,
                                    double speed_m_per_s,
                                    std::span<control::Controller* const> controllers,
                                    const control::ActuatorSpec& actuator, const SimConfig& config,
                                    std::span<const double> frequency_hz,
                                    const SineDwellConfig& dwell, const DwellProgress& progress) {
  const std::size_t one[] = {signal};
  return std::move(sine_dwell(plant, one, speed_m_per_s, controllers, actuator, config,
                              frequency_hz, dwell, progress)
                       .front());
}

}  // namespace ridelab::sim
