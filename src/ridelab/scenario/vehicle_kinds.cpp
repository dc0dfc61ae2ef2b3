// The vehicle models, registered once: in model::VehicleSpec's order, each with the reader of
// its [vehicle] keys and sub-tables. The names are model::vehicle_kinds().
#include <array>
#include <cstdio>
#include <cstdlib>

#include "ridelab/scenario/kinds.hpp"

namespace ridelab::scenario::detail {
namespace {

// The paper's keys, its values by default (Section 2.1).
// The corner's keys, a quarter car's and a half car's axle's alike: the paper's Section 2.1.
Doc wheel_mass() {
  return {.what = "Unsprung mass m2 (wheel, axle, brake).", .range = above(0)};
}
Doc spring_rate() {
  return {.what = "Suspension spring rate k1.", .range = at_least(0)};
}
Doc tyre_rate() {
  return {.what = "Tyre stiffness k2.", .range = above(0)};
}
Doc damping() {
  return {.what = "Passive suspension damping b1.", .range = at_least(0)};
}
Doc tyre_damping() {
  return {.what = "Tyre damping b2.", .range = at_least(0)};
}

model::QuarterCarParams read_quarter_car_keys(TableReader& r) {
  model::QuarterCarParams v;
  v.body_mass_kg = r.number("body_mass_kg", v.body_mass_kg,
                            {.what = "Sprung mass m1 of the corner.", .range = above(0)});
  v.wheel_mass_kg = r.number("wheel_mass_kg", v.wheel_mass_kg, wheel_mass());
  v.spring_rate_N_per_m = r.number("spring_rate_N_per_m", v.spring_rate_N_per_m, spring_rate());
  v.tyre_rate_N_per_m = r.number("tyre_rate_N_per_m", v.tyre_rate_N_per_m, tyre_rate());
  v.damping_N_s_per_m = r.number("damping_N_s_per_m", v.damping_N_s_per_m, damping());
  v.tyre_damping_N_s_per_m =
      r.number("tyre_damping_N_s_per_m", v.tyre_damping_N_s_per_m, tyre_damping());
  return v;
}

// A required sub-table of [vehicle]: an error naming it and the model when absent.
const toml::table& required_table(TableReader& r, const std::string& key, const std::string& model,
                                  const std::string& keys, const char* what) {
  const toml::table* t = r.sub_table(key, {.what = what}, true);
  if (!t)
    r.fail(nullptr, key,
           "is required for model = \"" + model + "\": a table [" + r.qualified(key) + "] with " +
               keys);
  return *t;
}

const char* const kCargoKeys = "mass_kg, stiffness_N_per_m, damping_N_s_per_m and restrained";

// [vehicle.cargo]: mass, packaging stiffness and damping required (no default goods);
// restrained true by default; position_m (required) only where the body has a length.
model::CargoParams read_cargo(const toml::table& t, TableReader& vehicle, bool with_position) {
  TableReader r = vehicle.child(t, "cargo");
  model::CargoParams c;
  c.mass_kg = r.required_number("mass_kg", {.what = "Mass of the goods.", .range = above(0)});
  c.stiffness_N_per_m =
      r.required_number("stiffness_N_per_m",
                        {.what = "Stiffness of the packaging under the goods.", .range = above(0)});
  c.damping_N_s_per_m = r.required_number(
      "damping_N_s_per_m", {.what = "Damping of the packaging.", .range = at_least(0)});
  c.restrained = r.boolean(
      "restrained", c.restrained,
      {.what = "Tied down; false: the goods can lift off their packaging and land again."});
  if (with_position) {
    c.position_m = r.required_number(
        "position_m",
        "is required: where the cargo sits, in m from the centre of gravity, positive forward",
        {.what = "Where the cargo sits from the centre of gravity, positive forward.",
         .range = noted("between -rear.axle_to_cg_m and front.axle_to_cg_m")});
  } else if (const toml::node* n = r.table().get("position_m")) {
    r.fail(n, "position_m",
           "only a half car's cargo has a position (model = \"half_car\"); on a quarter car the "
           "cargo sits on the one body point");
  }
  r.finish();
  return c;
}

model::VehicleSpec read_quarter_car(TableReader& r) {
  return read_quarter_car_keys(r);
}

model::VehicleSpec read_quarter_car_cargo(TableReader& r) {
  model::QuarterCarCargoParams v;
  v.car = read_quarter_car_keys(r);
  v.cargo = read_cargo(
      required_table(r, "cargo", "quarter_car_cargo", kCargoKeys, "The goods: [vehicle.cargo]."), r,
      false);
  return v;
}

model::AxleParams read_axle(TableReader& vehicle, const std::string& key) {
  const toml::table& t = required_table(
      vehicle, key, "half_car",
      "axle_to_cg_m, wheel_mass_kg, spring_rate_N_per_m, damping_N_s_per_m, "
      "tyre_rate_N_per_m and tyre_damping_N_s_per_m",
      key == "front" ? "The front axle: [vehicle.front]." : "The rear axle: [vehicle.rear].");
  TableReader r = vehicle.child(t, key);
  model::AxleParams a;  // every key required: no silent defaults for a vehicle's axle
  a.axle_to_cg_m = r.required_number(
      "axle_to_cg_m",
      {.what = "Distance from the axle to the centre of gravity.", .range = above(0)});
  a.wheel_mass_kg = r.required_number("wheel_mass_kg", wheel_mass());
  a.spring_rate_N_per_m = r.required_number("spring_rate_N_per_m", spring_rate());
  a.damping_N_s_per_m = r.required_number("damping_N_s_per_m", damping());
  a.tyre_rate_N_per_m = r.required_number("tyre_rate_N_per_m", tyre_rate());
  a.tyre_damping_N_s_per_m = r.required_number("tyre_damping_N_s_per_m", tyre_damping());
  r.finish();
  return a;
}

model::VehicleSpec read_half_car(TableReader& r) {
  model::HalfCarParams v;
  v.body_mass_kg = r.required_number("body_mass_kg",
                                     {.what = "Sprung mass of the whole body.", .range = above(0)});
  v.pitch_inertia_kg_m2 = r.required_number(
      "pitch_inertia_kg_m2",
      {.what = "Pitch inertia of the body about its centre of gravity.", .range = above(0)});
  v.front = read_axle(r, "front");
  v.rear = read_axle(r, "rear");
  if (const toml::table* cargo =
          r.sub_table("cargo", {.what = "Optional goods: [vehicle.cargo], with position_m."}))
    v.cargo = read_cargo(*cargo, r, true);
  return v;
}

double no_wheelbase(const model::VehicleSpec&) {
  return 0;
}
double half_car_wheelbase(const model::VehicleSpec& v) {
  return std::get<model::HalfCarParams>(v).wheelbase_m();
}

struct VehicleKindEntry {
  model::VehicleSpec (*read)(TableReader&);
  bool carries_cargo;
  /// The distance from the first road contact to the last (0: one contact).
  double (*wheelbase_m)(const model::VehicleSpec&);
};

// In model::VehicleSpec's order (checked at the first read); names from model::vehicle_kinds().
constexpr VehicleKindEntry kKinds[] = {
    {read_quarter_car, false, no_wheelbase},
    {read_quarter_car_cargo, true, no_wheelbase},
    {read_half_car, true, half_car_wheelbase},
};
static_assert(std::size(kKinds) == std::variant_size_v<model::VehicleSpec>,
              "one entry per VehicleSpec alternative");

}  // namespace

std::vector<std::string> models_with_cargo() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < std::size(kKinds); ++i)
    if (kKinds[i].carries_cargo) out.push_back(model::vehicle_kinds()[i]);
  return out;
}

double wheelbase_m(const model::VehicleSpec& v) {
  return kKinds[v.index()].wheelbase_m(v);
}

model::VehicleSpec read_vehicle(TableReader& r) {
  const std::vector<std::string>& names = model::vehicle_kinds();
  if (names.size() != std::size(kKinds)) {  // an internal invariant
    std::fprintf(stderr, "ridelab: the scenario's vehicle kinds do not match model's\n");
    std::abort();
  }
  const std::string model =
      r.string("model", names.front(), {.what = "The vehicle model.", .choices = names});
  std::size_t i = 0;
  while (i < names.size() && names[i] != model)
    ++i;
  if (i == names.size())
    r.fail("model", excerpt(model) + " is not a vehicle model; expected " + listed(names));
  if (!kKinds[i].carries_cargo)
    if (const toml::node* cargo = r.table().get("cargo"))
      r.fail(cargo, "cargo",
             "model = \"" + model + "\" cannot carry cargo; the models that can: " +
                 listed(models_with_cargo(), " and "));
  model::VehicleSpec v = kKinds[i].read(r);
  if (v.index() != i) {  // an internal invariant
    std::fprintf(stderr, "ridelab: vehicle kind '%s' out of order\n", model.c_str());
    std::abort();
  }
  r.check([&] { model::validate(v); });
  return v;
}

}  // namespace ridelab::scenario::detail
