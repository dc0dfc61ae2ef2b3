#pragma once
// Transmissibility: the frequency response from the road to a signal, for a scenario's vehicle
// under one of its controllers, exact where the closed loop is linear (passive, an ideal PID
// with an ideal actuator: model/frequency_response.hpp) and measured by sine dwells otherwise
// (sim/sine_dwell.hpp); and the figures of it for every controller of a scenario.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/model/frequency_response.hpp"
#include "ridelab/report/figures.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/sine_dwell.hpp"

namespace ridelab::report {

/// A signal the plant does not have (the message lists those it has): the response's output.
class UnknownSignal : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// ResponseMethod::exact where it does not apply: `why()` is exact_refusal()'s text.
class NoExactResponse : public std::invalid_argument {
 public:
  explicit NoExactResponse(const std::string& why)
      : std::invalid_argument(why +
                              ": its response has no exact form (the sine method measures "
                              "it)"),
        why_(why) {}
  const std::string& why() const noexcept { return why_; }

 private:
  std::string why_;
};

enum class ResponseMethod { exact, sine };

/// Why the exact method does not apply to this controller of this scenario ("the fuzzy
/// controller \"fuzzy\" is not linear"), or "" when it does.
std::string exact_refusal(const scenario::Scenario& s, const scenario::ControllerSpec& c);

/// A note on what the exact method computes for this vehicle, or "": with unrestrained cargo, the
/// cargo in contact (a linearisation valid while it never lifts off).
std::string exact_note(const scenario::Scenario& s);

/// What `ridelab modes` prints: the passive vehicle's modes (undamped and damped frequency,
/// damping ratio, shape, participation per degree of freedom) and exact_note's caveat.
nlohmann::ordered_json modes_json(const scenario::Scenario& s);

/// The controller `response` uses when none is named: the scenario's controller named
/// "passive", else its first passive one, else a plain passive one (u = 0) named "passive".
scenario::ControllerSpec default_response_controller(const scenario::Scenario& s);

/// The response of `signal` (a name from the plant's signals: std::invalid_argument listing them
/// otherwise) under `c` at the frequencies given. ResponseMethod::exact throws
/// std::invalid_argument with exact_refusal() when it does not apply. Throws what sine_dwell and
/// prepare_run throw.
model::FrequencyResponse scenario_response(
    const scenario::Scenario& s, const scenario::ControllerSpec& c, const std::string& signal,
    std::span<const double> frequency_hz, ResponseMethod method,
    const sim::SineDwellConfig& dwell = {}, const sim::DwellProgress& progress = {});

/// The same for several signals at once (one sine dwell per frequency serves them all).
std::vector<model::FrequencyResponse> scenario_responses(const scenario::Scenario& s,
                                                         const scenario::ControllerSpec& c,
                                                         std::span<const std::string> signals,
                                                         std::span<const double> frequency_hz,
                                                         ResponseMethod method,
                                                         const sim::SineDwellConfig& dwell = {},
                                                         const sim::DwellProgress& progress = {});

struct TransmissibilityOptions {
  double from_hz = 0.5, to_hz = 50.0;
  std::size_t exact_points = 200;  ///< for the controllers with an exact response
  std::size_t sine_points = 30;    ///< for the others (each point is a simulation)
  sim::SineDwellConfig dwell;
};

/// One figure per signal: the body or floor acceleration, the cargo acceleration when there is
/// cargo, the first corner's deflection and tyre force. Each is `transmissibility_<signal>.dat`
/// (frequency_hz, then one magnitude column per controller; the sine-measured controllers' rows
/// at their own frequencies in a separate block of the same columns, "nan" elsewhere) and a
/// log-log gnuplot figure of it, written into `dir` (created). Every controller of the scenario
/// is drawn (exact where exact_refusal() is "", sine dwells otherwise); with none, the plain
/// passive one.
std::vector<Figure> transmissibility_figures(const scenario::Scenario& s, const std::string& dir,
                                             const TransmissibilityOptions& opt = {});

}  // namespace ridelab::report
