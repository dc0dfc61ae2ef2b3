#pragma once
// What a plant is, to the simulator and everything after it: named states, actuators, road
// contacts and signals, and its equations. A plant is immutable; the state of a run lives in the
// simulator. Every vehicle model (quarter_car, quarter_car_cargo, half_car) is one of these.
//
// Sign conventions: displacements up positive from static equilibrium, pitch nose up positive;
// an actuator pushes its body point up (+u) and its wheel down (-u); each contact's road height
// is W (up positive) and its rate dW/dt.
#include <cstddef>
#include <string>
#include <vector>

#include "ridelab/model/mechanical.hpp"
#include "ridelab/model/quarter_car.hpp"

namespace ridelab::model {

/// Standard gravity [m/s^2].
inline constexpr double kGravity_m_s2 = 9.80665;

/// One recorded signal: its column name (the unit in the name, "front_tyre_force_N") and its
/// unit alone ("N"), and a label for figures ("front tyre force").
struct SignalInfo {
  std::string name, unit, label;
};

/// A tyre. `offset_m` is its position along the vehicle from the centre of gravity, positive
/// forward: the road reaches a contact (leading offset - offset_m) / speed after the leading one.
struct Contact {
  std::string name;
  double offset_m = 0;
};

/// What a single-corner controller (passive, pid, fuzzy, blend, fuzzy_pid) sees at one actuator:
/// indices into the signal vector. Relative quantities are body minus wheel at that corner
/// (the paper's X1-X2, V1-V2, A1-A2). `prefix` is "" for the quarter cars, "front_"/"rear_".
struct Corner {
  std::string actuator, prefix;
  std::size_t deflection = 0, velocity = 0, acceleration = 0;  // X1-X2, V1-V2, A1-A2
  std::size_t body_velocity = 0, body_acceleration = 0;        // the body point above the axle
  std::size_t wheel_velocity = 0, wheel_acceleration = 0;
  std::size_t tyre_force = 0;  ///< the dynamic tyre force at this corner
  std::size_t force = 0;       ///< the actuator's applied force
  double static_load_N = 0;    ///< the static load on this corner's tyre
};

/// Where the goods are: the signal indices the cargo metrics read. Without cargo `present` is
/// false and the other indices are unused.
struct CargoSignals {
  bool present = false;
  bool restrained = true;
  std::size_t position = 0, velocity = 0, acceleration = 0, gap = 0, contact_force = 0;
  std::size_t relative_velocity = 0;  ///< the cargo's velocity relative to the floor under it
  double mass_kg = 0;
};

class Plant {
 public:
  virtual ~Plant() = default;

  /// The model's kind ("quarter_car", "quarter_car_cargo", "half_car").
  virtual const std::string& kind() const noexcept = 0;
  /// The state vector's labels: each dof, then each dof's rate (body_m, ..., body_velocity_m_s).
  virtual const std::vector<std::string>& state_names() const noexcept = 0;
  virtual const std::vector<std::string>& actuators() const noexcept = 0;
  virtual const std::vector<Contact>& contacts() const noexcept = 0;
  /// Every signal observe() fills, in order. Road inputs and the applied forces are signals too.
  virtual const std::vector<SignalInfo>& signals() const noexcept = 0;
  /// One per actuator, in actuators() order.
  virtual const std::vector<Corner>& corners() const noexcept = 0;
  virtual const CargoSignals& cargo() const noexcept = 0;
  /// The signal the comfort and goods metrics read as the load floor's acceleration
  /// (body_accel_m_s2 for the quarter cars, floor_accel_m_s2 for the half car).
  virtual std::size_t floor_acceleration() const noexcept = 0;
  /// The signal whose time derivative `acceleration` is (the floor's or the cargo's velocity),
  /// or signals().size() when none is recorded. A period's mean acceleration is then exactly
  /// the velocity's change over it, whatever the solver: metrics/ride.hpp reads comfort from it.
  virtual std::size_t velocity_signal(std::size_t acceleration) const noexcept {
    (void)acceleration;
    return signals().size();
  }

  /// dx/dt for state x, one force per actuator and one road input per contact. Nonlinear plants
  /// (unrestrained cargo) switch here; the simulator integrates them with a small fixed step.
  virtual void derivatives(const double* x, const double* forces_N, const RoadInput* road,
                           double* dxdt) const noexcept = 0;
  /// Fills every signal (size signals()) for the same arguments, accelerations included.
  virtual void observe(const double* x, const double* forces_N, const RoadInput* road,
                       double* signals) const noexcept = 0;
  /// Both observations a controller sample needs: the signals with the forces held since the
  /// previous sample (`seen`, what the controllers measure) and with the new forces (`record`).
  /// The default calls observe() twice; linear plants add the forces' change to `seen`.
  virtual void observe_both(const double* x, const double* previous_forces_N,
                            const double* forces_N, const RoadInput* road, const double* seen,
                            double* record) const noexcept {
    (void)seen;
    (void)previous_forces_N;
    observe(x, forces_N, road, record);
  }
  /// The plant's linear form, or nullptr when it is not linear (an unrestrained cargo). A
  /// plant with one is integrated on matrices (rk4 as a matrix recurrence, or exactly).
  virtual const MechanicalModel* linear() const noexcept = 0;

  std::size_t state_size() const noexcept { return state_names().size(); }
  /// The index of a signal by name, or signals().size() when there is none.
  std::size_t signal_index(const std::string& name) const noexcept;
};

}  // namespace ridelab::model
