#pragma once
// The half car: bounce z and pitch theta of the body (theta positive nose up), a wheel under
// each axle, a suspension (spring, damper and actuator) at each axle, optionally cargo on the
// floor. The body point above the front axle moves z + a theta, above the rear z - b theta
// (a, b: the axles' distances from the centre of gravity); the floor under cargo at position p
// moves z + p theta. The road is one track: the rear tyre meets the front tyre's road
// (a + b) / speed later.
#include <memory>
#include <optional>

#include "ridelab/model/cargo.hpp"
#include "ridelab/model/mechanical.hpp"
#include "ridelab/model/plant.hpp"

namespace ridelab::model {

struct AxleParams {
  double axle_to_cg_m = 1.5;
  double wheel_mass_kg = 80.0;
  double spring_rate_N_per_m = 6.0e4;
  double damping_N_s_per_m = 4000.0;
  double tyre_rate_N_per_m = 3.0e5;
  double tyre_damping_N_s_per_m = 0.0;
};

struct HalfCarParams {
  double body_mass_kg = 1500.0;
  double pitch_inertia_kg_m2 = 2500.0;
  AxleParams front, rear;
  std::optional<CargoParams> cargo;
  /// Throws FieldError naming the field ("front.wheel_mass_kg must be ...", or
  /// "cargo.position_m ... beyond the body").
  void validate() const;
  double wheelbase_m() const noexcept { return front.axle_to_cg_m + rear.axle_to_cg_m; }
};

/// dofs: body_m (heave at the centre of gravity), pitch_rad, front_wheel_m, rear_wheel_m and,
/// with cargo, cargo_m; actuators front, rear; contacts front, rear.
MechanicalModel half_car_model(const HalfCarParams& p);

/// The plant ("half_car"): actuators and contacts front, rear (offsets +a, -b). Signals:
/// body_m, body_velocity_m_s, body_accel_m_s2 (heave at the centre of gravity), pitch_rad,
/// pitch_rate_rad_s, pitch_accel_rad_s2; per axle, prefixed front_ / rear_: road_m,
/// road_rate_m_s, body_m (the body above the axle), body_velocity_m_s, body_accel_m_s2,
/// wheel_m, wheel_velocity_m_s, wheel_accel_m_s2, deflection_m, velocity_m_s,
/// acceleration_m_s2, tyre_force_N, force_N; floor_velocity_m_s and floor_accel_m_s2 (at the
/// cargo's position, else at the centre of gravity); with cargo cargo_m, cargo_velocity_m_s,
/// cargo_accel_m_s2, cargo_floor_gap_m, cargo_contact_force_N.
std::unique_ptr<const Plant> half_car_plant(const HalfCarParams& p);

}  // namespace ridelab::model
