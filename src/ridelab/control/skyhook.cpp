#include "ridelab/control/skyhook.hpp"

#include <cmath>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

void SkyhookGains::validate() const {
  for (auto [c, name] : {std::pair{sky_damping_N_s_per_m, "sky_damping_N_s_per_m"},
                         {ground_damping_N_s_per_m, "ground_damping_N_s_per_m"},
                         {passive_damping_N_s_per_m, "passive_damping_N_s_per_m"}})
    if (!std::isfinite(c) || c < 0)
      throw FieldError(name, "must be a finite number >= 0, got " + shown_number(c));
}

Skyhook::Skyhook(SkyhookGains g) : g_(g) {
  g_.validate();
}

double Skyhook::force_N(const Measurement& m, double) {
  return -g_.sky_damping_N_s_per_m * m.body_velocity_m_per_s +
         g_.ground_damping_N_s_per_m * m.wheel_velocity_m_per_s -
         g_.passive_damping_N_s_per_m * m.velocity_m_per_s;
}

std::optional<LinearLaw> Skyhook::linear_law(const model::MechanicalPlant& plant,
                                             std::size_t corner, double) const {
  const model::Corner& c = plant.corners().at(corner);
  Eigen::MatrixXd Y(3, static_cast<Eigen::Index>(law_input_width(plant)));
  Y.row(0) = signal_row(plant, c.body_velocity);
  Y.row(1) = signal_row(plant, c.wheel_velocity);
  Y.row(2) = signal_row(plant, c.velocity);
  return static_law(std::move(Y),
                    Eigen::RowVectorXd{{-g_.sky_damping_N_s_per_m, g_.ground_damping_N_s_per_m,
                                        -g_.passive_damping_N_s_per_m}});
}

}  // namespace ridelab::control
