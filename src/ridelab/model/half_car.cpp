#include "ridelab/model/half_car.hpp"

#include "ridelab/model/assembly.hpp"

namespace ridelab::model {
using detail::Assembly;
using detail::at;
using detail::check_parameter;
using detail::Signals;
using detail::unit;

void HalfCarParams::validate() const {
  check_parameter(body_mass_kg, "body_mass_kg", true);
  check_parameter(pitch_inertia_kg_m2, "pitch_inertia_kg_m2", true);
  for (const auto& [axle, name] : {std::pair{&front, "front"}, std::pair{&rear, "rear"}}) {
    const std::string p = std::string(name) + ".";
    check_parameter(axle->axle_to_cg_m, p + "axle_to_cg_m", true);
    check_parameter(axle->wheel_mass_kg, p + "wheel_mass_kg", true);
    check_parameter(axle->spring_rate_N_per_m, p + "spring_rate_N_per_m", false);
    check_parameter(axle->damping_N_s_per_m, p + "damping_N_s_per_m", false);
    check_parameter(axle->tyre_rate_N_per_m, p + "tyre_rate_N_per_m", true);
    check_parameter(axle->tyre_damping_N_s_per_m, p + "tyre_damping_N_s_per_m", false);
  }
  if (cargo) {
    cargo->validate();
    if (cargo->position_m > front.axle_to_cg_m || cargo->position_m < -rear.axle_to_cg_m) {
      throw FieldError("cargo.position_m",
                       shown_number(cargo->position_m) +
                           " m is beyond the body: it must lie between the rear axle (-" +
                           shown_number(rear.axle_to_cg_m) + " m) and the front axle (" +
                           shown_number(front.axle_to_cg_m) + " m), positive forward");
    }
  }
}

MechanicalModel half_car_model(const HalfCarParams& p) {
  p.validate();
  const Eigen::Index n = p.cargo ? 5 : 4;
  const double fa = p.front.axle_to_cg_m, rb = p.rear.axle_to_cg_m;
  Assembly a(n, 2, 2);
  a.dof(0, "body_m", "bounce", p.body_mass_kg);
  a.dof(1, "pitch_rad", "pitch", p.pitch_inertia_kg_m2, 0.5 * (fa + rb));
  a.dof(2, "front_wheel_m", "front wheel hop", p.front.wheel_mass_kg);
  a.dof(3, "rear_wheel_m", "rear wheel hop", p.rear.wheel_mass_kg);
  const Eigen::VectorXd front = unit(n, {{0, 1.0}, {1, fa}, {2, -1.0}});
  const Eigen::VectorXd rear = unit(n, {{0, 1.0}, {1, -rb}, {3, -1.0}});
  a.element(front, p.front.spring_rate_N_per_m, p.front.damping_N_s_per_m);
  a.element(rear, p.rear.spring_rate_N_per_m, p.rear.damping_N_s_per_m);
  a.m.Bu.col(0) = front;
  a.m.Bu.col(1) = rear;
  a.tyre(2, 0, p.front.tyre_rate_N_per_m, p.front.tyre_damping_N_s_per_m);
  a.tyre(3, 1, p.rear.tyre_rate_N_per_m, p.rear.tyre_damping_N_s_per_m);
  if (p.cargo) {
    const double pos = p.cargo->position_m;
    a.dof(4, "cargo_m", "cargo", p.cargo->mass_kg);
    a.element(unit(n, {{4, 1.0}, {0, -1.0}, {1, -pos}}), p.cargo->stiffness_N_per_m,
              p.cargo->damping_N_s_per_m);
    a.m.shape_coordinates = Eigen::MatrixXd::Identity(n, n);
    a.m.shape_coordinates.row(4) = unit(n, {{4, 1.0}, {0, -1.0}, {1, -pos}}).transpose();
  }
  a.m.actuators = {"front", "rear"};
  a.m.contacts = {"front", "rear"};
  return a.m;
}

std::unique_ptr<const Plant> half_car_plant(const HalfCarParams& p) {
  MechanicalPlantSpec spec;
  spec.kind = "half_car";
  spec.model = half_car_model(p);
  const std::size_t n = spec.model.size();
  const double fa = p.front.axle_to_cg_m, rb = p.rear.axle_to_cg_m, wb = fa + rb;
  Signals s(n, 2, 2);
  const Eigen::Index z = 0, th = 1;
  s.add("body_m", "m", "body heave").q(z) = 1;
  s.add("body_velocity_m_s", "m/s", "body heave velocity").qd(z) = 1;
  s.add("body_accel_m_s2", "m/s^2", "body heave acceleration").qdd(z) = 1;
  s.add("pitch_rad", "rad", "pitch").q(th) = 1;
  s.add("pitch_rate_rad_s", "rad/s", "pitch rate").qd(th) = 1;
  s.add("pitch_accel_rad_s2", "rad/s^2", "pitch acceleration").qdd(th) = 1;
  const double cargo_mass = p.cargo ? p.cargo->mass_kg : 0.0;
  const double cargo_at = p.cargo ? p.cargo->position_m : 0.0;
  struct Axle {
    const char* name;
    const AxleParams* params;
    double lever;  // the body point above the axle moves z + lever theta
    Eigen::Index wheel;
    Eigen::Index index;  // actuator and contact
    double body_share;   // of the sprung masses' weight, by the lever rule
  };
  const Axle axles[] = {{"front", &p.front, fa, 2, 0, rb / wb},
                        {"rear", &p.rear, -rb, 3, 1, fa / wb}};
  for (const Axle& ax : axles) {
    const std::string x = std::string(ax.name) + "_";
    const std::string label = std::string(ax.name) + " ";
    const auto body_point = [&](LinearSignal& sig, Eigen::VectorXd LinearSignal::*part) {
      (sig.*part)(z) = 1;
      (sig.*part)(th) = ax.lever;
      return &sig;
    };
    s.add(x + "road_m", "m", label + "road height").w(ax.index) = 1;
    s.add(x + "road_rate_m_s", "m/s", label + "road rate").wd(ax.index) = 1;
    body_point(s.add(x + "body_m", "m", label + "body"), &LinearSignal::q);
    body_point(s.add(x + "body_velocity_m_s", "m/s", label + "body velocity"), &LinearSignal::qd);
    body_point(s.add(x + "body_accel_m_s2", "m/s^2", label + "body acceleration"),
               &LinearSignal::qdd);
    s.add(x + "wheel_m", "m", label + "wheel").q(ax.wheel) = 1;
    s.add(x + "wheel_velocity_m_s", "m/s", label + "wheel velocity").qd(ax.wheel) = 1;
    s.add(x + "wheel_accel_m_s2", "m/s^2", label + "wheel acceleration").qdd(ax.wheel) = 1;
    body_point(s.add(x + "deflection_m", "m", label + "deflection"), &LinearSignal::q)
        ->q(ax.wheel) = -1;
    body_point(s.add(x + "velocity_m_s", "m/s", label + "velocity"), &LinearSignal::qd)
        ->qd(ax.wheel) = -1;
    body_point(s.add(x + "acceleration_m_s2", "m/s^2", label + "acceleration"), &LinearSignal::qdd)
        ->qdd(ax.wheel) = -1;
    auto& tyre = s.add(x + "tyre_force_N", "N", label + "dynamic tyre force");
    tyre.w(ax.index) = ax.params->tyre_rate_N_per_m;
    tyre.q(ax.wheel) = -ax.params->tyre_rate_N_per_m;
    tyre.wd(ax.index) = ax.params->tyre_damping_N_s_per_m;
    tyre.qd(ax.wheel) = -ax.params->tyre_damping_N_s_per_m;
    s.add(x + "force_N", "N", label + "actuator force").u(ax.index) = 1;
  }
  auto& floor_velocity = s.add("floor_velocity_m_s", "m/s", "floor velocity");
  floor_velocity.qd(z) = 1;
  floor_velocity.qd(th) = cargo_at;
  auto& floor = s.add("floor_accel_m_s2", "m/s^2", "floor acceleration");
  floor.qdd(z) = 1;
  floor.qdd(th) = cargo_at;
  if (p.cargo) {
    const Eigen::Index c = 4;
    s.add("cargo_m", "m", "cargo").q(c) = 1;
    s.add("cargo_velocity_m_s", "m/s", "cargo velocity").qd(c) = 1;
    s.add("cargo_accel_m_s2", "m/s^2", "cargo acceleration").qdd(c) = 1;
    auto& rel = s.add("cargo_relative_velocity_m_s", "m/s", "cargo velocity relative to the floor");
    rel.qd(c) = 1;
    rel.qd(z) = -1;
    rel.qd(th) = -cargo_at;
    spec.cargo = PackagingContact{4,
                                  unit(at(n), {{c, 1.0}, {z, -1.0}, {th, -cargo_at}}),
                                  p.cargo->mass_kg,
                                  p.cargo->stiffness_N_per_m,
                                  p.cargo->damping_N_s_per_m,
                                  p.cargo->restrained,
                                  "cargo_"};
  }
  for (const Axle& ax : axles) {
    const std::string x = std::string(ax.name) + "_";
    // the lever rule: a mass at position x rests (b + x) / wb on the front axle
    const double cargo_share = ax.index == 0 ? (rb + cargo_at) / wb : (fa - cargo_at) / wb;
    const double static_load_N =
        (p.body_mass_kg * ax.body_share + ax.params->wheel_mass_kg + cargo_mass * cargo_share) *
        kGravity_m_s2;
    spec.corners.push_back(detail::corner(s, ax.name, x, static_load_N));
  }
  spec.contacts = {{"front", fa}, {"rear", -rb}};
  spec.signals = std::move(s.list);
  spec.floor_signal = "floor_accel_m_s2";
  return std::make_unique<MechanicalPlant>(std::move(spec));
}

}  // namespace ridelab::model
