#pragma once
// The simulation loop: a plant integrated between controller samples with the force held
// (zero-order hold); signals recorded at every sample. Time is t0 + n dt, never accumulated.
#include <array>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/control/controller.hpp"
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/profile.hpp"

namespace ridelab::sim {

enum class Solver {
  rk4,         ///< classical RK4, fixed step, as a matrix recurrence (LinearRk4): the default
  rk4_odeint,  ///< the same RK4 stepped by Boost.Odeint through the equations (slower)
  dopri5,      ///< Dormand-Prince 5(4), adaptive, restarted at each controller sample
};
std::string to_string(Solver s);

struct SimConfig {
  double duration_s = 5.0;
  double step_s = 1e-4;  ///< RK4 step; for dopri5 the largest first step
  double controller_rate_hz = 1000.0;
  Solver solver = Solver::rk4;
  double dopri5_tolerance = 1e-10;  ///< absolute and relative, dopri5 only
  /// Throws std::invalid_argument: non-positive values, or a controller period that is not a
  /// whole multiple of the step (RK4).
  void validate() const;
  std::size_t samples() const;   ///< number of controller periods in the run
  std::size_t substeps() const;  ///< RK4 steps per controller period
};

/// Signals at each controller sample, in SI units (the names carry them).
struct Trace {
  std::vector<double> t_s, road_m, road_rate_m_per_s, body_m, wheel_m, body_velocity_m_per_s,
      wheel_velocity_m_per_s, deflection_m, velocity_m_per_s, acceleration_m_per_s2,
      body_accel_m_per_s2, wheel_accel_m_per_s2, tyre_force_N, force_N;
  std::size_t size() const noexcept { return t_s.size(); }
  /// Every signal, for loops over all of them.
  std::array<std::vector<double>*, 14> signals() noexcept {
    return {&t_s,
            &road_m,
            &road_rate_m_per_s,
            &body_m,
            &wheel_m,
            &body_velocity_m_per_s,
            &wheel_velocity_m_per_s,
            &deflection_m,
            &velocity_m_per_s,
            &acceleration_m_per_s2,
            &body_accel_m_per_s2,
            &wheel_accel_m_per_s2,
            &tyre_force_N,
            &force_N};
  }
};

/// Called during a run with (samples done, samples in all), every 4096 samples and at the end:
/// long runs show progress with it.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// A run that blew up: a NaN, an infinity or a runaway state. The message says when and which
/// state; callers that know the controller's name put it in front.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs one simulation from rest at static equilibrium. The controller and actuator are reset
/// first. Accelerations recorded at a sample use the force applied from that sample on; the
/// controller's measurement uses the force held since the previous sample. A run polls the
/// interrupt flag (interrupt.hpp) and throws Interrupted after Ctrl-C.
Trace simulate(const model::QuarterCarParams& vehicle, const road::Profile& road,
               control::Controller& controller, const control::ActuatorSpec& actuator,
               const SimConfig& config, model::State initial = {0, 0, 0, 0},
               const Progress& progress = {});

/// The same into an existing Trace, whose vectors keep their capacity: loops that run many
/// simulations (sweeps, tuning) reuse one Trace per thread and allocate nothing after the first.
void simulate_into(Trace& trace, const model::QuarterCarParams& vehicle, const road::Profile& road,
                   control::Controller& controller, const control::ActuatorSpec& actuator,
                   const SimConfig& config, model::State initial = {0, 0, 0, 0},
                   const Progress& progress = {});

}  // namespace ridelab::sim
