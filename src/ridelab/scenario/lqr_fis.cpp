#include "ridelab/scenario/lqr_fis.hpp"

#include <cmath>
#include <stdexcept>

#include "ridelab/control/lqr.hpp"
#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/scenario/physical_fis.hpp"

namespace ridelab::scenario {

fuzzy::Fis lqr_as_fis(const Scenario& s, const std::string& controller, double range_sigmas) {
  const ControllerSpec* c = find_controller(s, controller);
  if (!c)
    throw std::invalid_argument("no controller '" + controller + "' (the scenario has " +
                                controller_names(s) + ")");
  if (c->kind() != ControllerKind::lqr)
    throw std::invalid_argument("controller '" + controller + "' is a " + kind_name(c->kind()) +
                                " controller, not an lqr one");
  if (!(range_sigmas > 0) || !std::isfinite(range_sigmas))
    throw std::invalid_argument("the range must be a positive number of RMS values");
  const auto plant = model::make_plant(s.vehicle);
  const auto* mechanical = dynamic_cast<const model::MechanicalPlant*>(plant.get());
  if (!mechanical) throw std::invalid_argument("the LQR needs a linear plant");
  if (plant->actuators().size() != 1)
    throw std::invalid_argument(
        "the vehicle has " + std::to_string(plant->actuators().size()) +
        " actuators, and a fuzzy controller gives each the same FIS: an LQR's law differs per "
        "actuator, so one FIS cannot reproduce it");
  const double intensity = design_road_intensity(s.road, s.road_speed_m_per_s);
  const auto law = control::design_lqr(*mechanical, std::get<LqrSpec>(c->params).design,
                                       s.sim.controller_rate_hz, intensity);
  const control::h2::Rms rms = control::h2::closed_loop_rms(law->design, law->K, intensity);
  return fuzzy::Fis(
      control::lqr_fis(*law, 0, controller, rms.state, rms.force_N.front(), range_sigmas));
}

}  // namespace ridelab::scenario
