#include "ridelab/model/vehicle.hpp"

#include <iterator>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/kind_names.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace ridelab::model {

void QuarterCarCargoParams::validate() const {
  car.validate();
  cargo.validate();
}

namespace {
// in VehicleSpec's order; a vehicle added to the variant without its name does not compile
constexpr const char* kVehicleKinds[] = {"quarter_car", "quarter_car_cargo", "half_car"};

const KindNames<VehicleSpec>& names() {
  static const KindNames<VehicleSpec> n(kVehicleKinds);
  return n;
}
}  // namespace

std::string kind_name(const VehicleSpec& v) {
  return names().of(v);
}

const std::vector<std::string>& vehicle_kinds() {
  return names().names();
}

void validate(const VehicleSpec& v) {
  std::visit([](const auto& p) { p.validate(); }, v);
}

std::unique_ptr<const Plant> make_plant(const VehicleSpec& v) {
  struct Visitor {
    std::unique_ptr<const Plant> operator()(const QuarterCarParams& p) const {
      return quarter_car_plant(p);
    }
    std::unique_ptr<const Plant> operator()(const QuarterCarCargoParams& p) const {
      return quarter_car_plant(p.car, &p.cargo);
    }
    std::unique_ptr<const Plant> operator()(const HalfCarParams& p) const {
      return half_car_plant(p);
    }
  };
  return std::visit(Visitor{}, v);
}

MechanicalModel mechanical_model(const VehicleSpec& v) {
  struct Visitor {
    MechanicalModel operator()(const QuarterCarParams& p) const { return quarter_car_model(p); }
    MechanicalModel operator()(const QuarterCarCargoParams& p) const {
      return quarter_car_model(p.car, &p.cargo);
    }
    MechanicalModel operator()(const HalfCarParams& p) const { return half_car_model(p); }
  };
  return std::visit(Visitor{}, v);
}

}  // namespace ridelab::model
