#pragma once
// The paper's quarter car, and the same with cargo on its load floor:
//   m1 x1'' = -k1 (x1 - x2) - b1 (x1' - x2') + u + kc (x3 - x1) + cc (x3' - x1')
//   m2 x2'' =  k1 (x1 - x2) + b1 (x1' - x2') + k2 (W - x2) + b2 (W' - x2') - u
//   m3 x3'' = -kc (x3 - x1) - cc (x3' - x1')
// x3 the cargo, from its static equilibrium; the cargo's weight rests on the body.
#include "ridelab/model/cargo.hpp"
#include "ridelab/model/mechanical.hpp"
#include "ridelab/model/quarter_car.hpp"

namespace ridelab::model {

/// dofs body_m, wheel_m and, with cargo, cargo_m; one actuator, one contact.
MechanicalModel quarter_car_model(const QuarterCarParams& p, const CargoParams* cargo = nullptr);

}  // namespace ridelab::model
