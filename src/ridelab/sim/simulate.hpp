#pragma once
// The simulation loop: any plant integrated between controller samples with the forces held
// (zero-order hold); every signal of the plant recorded at every sample into a Trace of named
// columns. Time is t0 + n dt, never accumulated.
//
// The measurement rule, in one place: at a sample the controllers see the plant's signals with
// the forces held since the previous sample (an accelerometer cannot see the force being
// decided); the trace records the signals with the forces applied from that sample on.
#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/control/controller.hpp"
#include "ridelab/model/plant.hpp"
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/sim/trace.hpp"

namespace ridelab::sim {

enum class Solver {
  rk4,         ///< classical RK4, fixed step; on matrices for linear plants (LinearRk4): default
  rk4_odeint,  ///< the same RK4 stepped by Boost.Odeint through the equations (slower)
  dopri5,      ///< Dormand-Prince 5(4), adaptive, restarted at each controller sample
  exact,       ///< linear plants: the exact discretisation over each controller period
};
std::string to_string(Solver s);

struct SimConfig {
  double duration_s = 5.0;
  double step_s = 1e-4;  ///< RK4 step; for dopri5 the largest first step; unused by exact
  double controller_rate_hz = 1000.0;
  Solver solver = Solver::rk4;
  double dopri5_tolerance = 1e-10;  ///< absolute and relative, dopri5 only
  /// Throws FieldError: non-positive values, or a controller period that is not a whole
  /// multiple of the step (RK4).
  void validate() const;
  std::size_t samples() const;   ///< number of controller periods in the run
  std::size_t substeps() const;  ///< RK4 steps per controller period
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

/// The road as the plant's contacts meet it: the profile is the leading contact's; a contact
/// `offset` behind it meets the same road offset / speed later (before t = 0 each kind defines
/// its road: flat for the bumps and steps, the profile's own for ISO roads and sines).
struct RoadDrive {
  const road::Profile* profile = nullptr;
  double speed_m_per_s = 0;  ///< needed when the contacts have different offsets
};

/// The columns a run records: t_s, the plant's signals, and each recorded actuator's
/// (control/actuator.hpp: its own columns, none for an exact ideal one), one row per
/// controller sample.
std::size_t recorded_columns(const model::Plant& plant, const control::ActuatorSpec& actuator);
/// The bytes of a run's trace, (samples + 1) rows x `columns` x 8, checked before the run against
/// kMaxTraceBytes (limits.hpp): throws FieldError("duration_s") saying the longest duration at
/// this controller rate, and what else to change.
void check_trace_memory(const SimConfig& config, std::size_t columns);

/// Runs one simulation from rest at static equilibrium (or from `initial`, in the order of
/// plant.state_names()). `controllers` holds one controller per actuator (a single-corner
/// controller instantiated once per axle); each is reset first, and sees its corner's
/// Measurement. Throws std::invalid_argument for a wrong number of controllers, a missing
/// speed, or a solver that does not fit the plant (exact needs a linear plant), SimulationError
/// when the run blows up or its trace would not fit (check_trace_memory), Interrupted after Ctrl-C
/// (the loop polls the flag).
void simulate_into(Trace& trace, const model::Plant& plant, const RoadDrive& road,
                   std::span<control::Controller* const> controllers,
                   const control::ActuatorSpec& actuator, const SimConfig& config,
                   const Progress& progress = {}, std::span<const double> initial = {});
Trace simulate(const model::Plant& plant, const RoadDrive& road,
               std::span<control::Controller* const> controllers,
               const control::ActuatorSpec& actuator, const SimConfig& config,
               const Progress& progress = {});

/// The paper's quarter car, one controller: the same run through quarter_car_plant().
/// `initial` is x1, x1', x2, x2'.
Trace simulate(const model::QuarterCarParams& vehicle, const road::Profile& road,
               control::Controller& controller, const control::ActuatorSpec& actuator,
               const SimConfig& config, model::State initial = {0, 0, 0, 0},
               const Progress& progress = {});
/// The same into an existing Trace, whose columns keep their capacity: loops that run many
/// simulations (sweeps, tuning) reuse one Trace per thread and allocate nothing after the first.
void simulate_into(Trace& trace, const model::QuarterCarParams& vehicle, const road::Profile& road,
                   control::Controller& controller, const control::ActuatorSpec& actuator,
                   const SimConfig& config, model::State initial = {0, 0, 0, 0},
                   const Progress& progress = {});

}  // namespace ridelab::sim
