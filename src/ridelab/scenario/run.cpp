#include "ridelab/scenario/run.hpp"

namespace ridelab::scenario {

SystemRun prepare_run(const Scenario& s, const ControllerSpec& spec) {
  SystemRun r;
  r.plant = model::make_plant(s.vehicle);
  std::weak_ptr<const control::LqrLaw> law;
  std::weak_ptr<const control::MpcLaw> mpc_law;
  BuildContext ctx;
  ctx.plant = r.plant.get();
  ctx.controller_rate_hz = s.sim.controller_rate_hz;
  ctx.road_intensity_m2_s3 = design_road_intensity(s.road, s.road_speed_m_per_s);
  ctx.lqr_cache = &law;
  ctx.actuator_spec = &s.actuator;
  ctx.mpc_cache = &mpc_law;
  for (std::size_t i = 0; i < r.plant->actuators().size(); ++i) {
    ctx.actuator = i;
    r.controllers.push_back(make_controller(spec, ctx));  // the first holds the law
  }
  return r;
}

void SystemRun::simulate_into(sim::Trace& trace, const Scenario& s, const sim::Progress& progress) {
  std::vector<control::Controller*> per_actuator;
  for (auto& c : controllers)
    per_actuator.push_back(c.get());
  sim::simulate_into(trace, *plant, {&s.road, s.road_speed_m_per_s}, per_actuator, s.actuator,
                     s.sim, progress);
}

std::array<std::string, 3> SystemRun::table2_columns() const {
  const model::Corner& c = plant->corners().front();
  const auto& info = plant->signals();
  return {info[c.deflection].name, info[c.velocity].name, info[c.acceleration].name};
}

}  // namespace ridelab::scenario
