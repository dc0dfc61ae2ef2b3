#include "ridelab/model/quarter_car.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ridelab/field_error.hpp"

namespace ridelab::model {

void QuarterCarParams::validate() const {
  const auto check = [](double v, const char* name, bool strictly_positive) {
    if (!std::isfinite(v) || v < 0 || (strictly_positive && v == 0))
      throw FieldError(name, std::string("must be a ") +
                                 (strictly_positive ? "positive" : "non-negative") +
                                 " finite number, got " + shown_number(v));
  };
  check(body_mass_kg, "body_mass_kg", true);
  check(wheel_mass_kg, "wheel_mass_kg", true);
  check(spring_rate_N_per_m, "spring_rate_N_per_m", false);
  check(tyre_rate_N_per_m, "tyre_rate_N_per_m", true);
  check(damping_N_s_per_m, "damping_N_s_per_m", false);
  check(tyre_damping_N_s_per_m, "tyre_damping_N_s_per_m", false);
}

StateSpace state_space(const QuarterCarParams& p) {
  const double m1 = p.body_mass_kg, m2 = p.wheel_mass_kg, k1 = p.spring_rate_N_per_m,
               k2 = p.tyre_rate_N_per_m, b1 = p.damping_N_s_per_m, b2 = p.tyre_damping_N_s_per_m;
  StateSpace ss;
  ss.A << 0, 1, 0, 0,                        //
      -k1 / m1, -b1 / m1, k1 / m1, b1 / m1,  //
      0, 0, 0, 1,                            //
      k1 / m2, b1 / m2, -(k1 + k2) / m2, -(b1 + b2) / m2;
  ss.B << 0, 0, 0,   //
      1 / m1, 0, 0,  //
      0, 0, 0,       //
      -1 / m2, k2 / m2, b2 / m2;
  return ss;
}

TransferFunctions transfer_functions(const QuarterCarParams& p) {
  const double M1 = p.body_mass_kg, M2 = p.wheel_mass_kg, K1 = p.spring_rate_N_per_m,
               K2 = p.tyre_rate_N_per_m, b1 = p.damping_N_s_per_m, b2 = p.tyre_damping_N_s_per_m;
  TransferFunctions tf;
  // Eq. 7: (M1 s^2 + b1 s + K1)(M2 s^2 + (b1 + b2) s + K1 + K2) - (b1 s + K1)^2
  tf.delta = {M1 * M2, M1 * (b1 + b2) + b1 * M2,
              M1 * (K1 + K2) + b1 * (b1 + b2) + K1 * M2 - b1 * b1,
              b1 * (K1 + K2) + K1 * (b1 + b2) - 2 * b1 * K1, K1 * (K1 + K2) - K1 * K1};
  tf.g1_num = {M1 + M2, b2, K2};               // Eq. 10
  tf.g2_num = {-M1 * b2, -M1 * K2, 0.0, 0.0};  // Eq. 11
  return tf;
}

}  // namespace ridelab::model
