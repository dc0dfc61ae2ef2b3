#pragma once
// A plant built from a linear mechanical model (mechanical.hpp) and a table of named signals,
// each a linear combination of the dofs' displacements, rates and accelerations, the actuator
// forces and the road inputs. Every vehicle model of ridelab is one: the vehicle's file builds
// its MechanicalModel and names its signals; this class does the arithmetic once for all.
//
// One nonlinearity is supported: cargo that rests on packaging without being tied down
// (unilateral contact). While the packaging is compressed it pushes with k*compression +
// c*compression_rate, never pulling; when that would be tensile, or the cargo has risen off
// the packaging, the contact force is 0 and the cargo flies under gravity. The difference from
// the linear (restrained) force enters as a generalised force along the packaging's direction.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ridelab/model/plant.hpp"

namespace ridelab::model {

/// y = q.q + qd.q' + qdd.q'' + u.forces + w.heights + wd.rates (each vector sized to match).
struct LinearSignal {
  SignalInfo info;
  Eigen::VectorXd q, qd, qdd, u, w, wd;
};

/// Cargo on packaging: the packaging's elongation is g.q (cargo minus floor), its static
/// compression m g / k. Contact force and gap are signals the plant computes itself.
struct PackagingContact {
  std::size_t cargo_dof = 0;
  Eigen::VectorXd g;  ///< elongation of the packaging per unit of each dof
  double mass_kg = 0, stiffness_N_per_m = 0, damping_N_s_per_m = 0;
  bool restrained = true;
  std::string prefix = "cargo_";
};

struct MechanicalPlantSpec {
  std::string kind;
  MechanicalModel model;
  std::vector<Contact> contacts;      ///< sized model.contacts
  std::vector<LinearSignal> signals;  ///< in recorded order (the cargo's come after them)
  std::vector<Corner> corners;        ///< one per actuator; indices into signals
  std::string floor_signal;           ///< the comfort metrics' floor acceleration
  std::optional<PackagingContact> cargo;
};

class MechanicalPlant final : public Plant {
 public:
  /// The largest state + inputs the hot loop's stack buffers hold.
  static constexpr std::size_t kMaxInputs = 64;
  /// Throws std::logic_error for inconsistent sizes (a programming error in a vehicle file).
  explicit MechanicalPlant(MechanicalPlantSpec spec);

  const std::string& kind() const noexcept override { return kind_; }
  const std::vector<std::string>& state_names() const noexcept override { return states_; }
  const std::vector<std::string>& actuators() const noexcept override { return model_.actuators; }
  const std::vector<Contact>& contacts() const noexcept override { return contacts_; }
  const std::vector<SignalInfo>& signals() const noexcept override { return infos_; }
  const std::vector<Corner>& corners() const noexcept override { return corners_; }
  const CargoSignals& cargo() const noexcept override { return cargo_signals_; }
  std::size_t floor_acceleration() const noexcept override { return floor_; }
  /// The signal that is only the dofs' rates, qd, with the acceleration's qdd.
  std::size_t velocity_signal(std::size_t acceleration) const noexcept override {
    return acceleration < velocity_of_.size() ? velocity_of_[acceleration] : infos_.size();
  }

  void derivatives(const double* x, const double* forces_N, const RoadInput* road,
                   double* dxdt) const noexcept override;
  void observe(const double* x, const double* forces_N, const RoadInput* road,
               double* signals) const noexcept override;
  void observe_both(const double* x, const double* previous_forces_N, const double* forces_N,
                    const RoadInput* road, const double* seen,
                    double* record) const noexcept override;
  /// nullptr with unrestrained cargo (the linear model is then the cargo in contact:
  /// in_contact_model()).
  const MechanicalModel* linear() const noexcept override { return nonlinear_ ? nullptr : &model_; }
  const MechanicalModel& in_contact_model() const noexcept { return model_; }

  /// A recorded signal's linear map: its coefficients over z = [x; u; w; w'; delta] (x = [q; q'],
  /// then one force per actuator, one height and one rate per contact, the unilateral contact's
  /// correction; z_width() in all), the q'' substitution included. Empty for the signals the
  /// plant computes itself (the unrestrained cargo's gap and contact force) and out of range.
  std::span<const double> output_row(std::size_t signal) const noexcept {
    if (signal >= rows_) return {};
    return {output_rows_.data() + signal * width_, width_};
  }
  std::size_t z_width() const noexcept { return width_; }

 private:
  // z = [x; u; w; w'; delta]: the state, the inputs and the unilateral contact's correction
  std::size_t fill_inputs(const double* x, const double* u, const RoadInput* road, double* z,
                          double* contact_force, double* gap) const noexcept;
  std::string kind_;
  MechanicalModel model_;
  std::vector<std::string> states_;
  std::vector<Contact> contacts_;
  std::vector<SignalInfo> infos_;
  std::vector<Corner> corners_;
  CargoSignals cargo_signals_;
  std::size_t floor_ = 0;
  std::vector<std::size_t> velocity_of_;  // per linear signal: velocity_signal(), or none
  std::optional<PackagingContact> pack_;
  bool nonlinear_ = false;
  std::size_t n_ = 0, m_ = 0, c_ = 0, width_ = 0;
  std::vector<double> deriv_;        // 2n x width, row-major
  std::vector<double> output_;       // linear signals x width, column-major (rows side by side)
  std::vector<double> output_rows_;  // the same, row-major (for analysis: output_row)
  std::size_t rows_ = 0;
};

}  // namespace ridelab::model
