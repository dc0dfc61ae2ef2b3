#include "ridelab/control/linear_law.hpp"

#include <stdexcept>

namespace ridelab::control {

std::size_t law_input_width(const model::MechanicalPlant& plant) {
  return plant.state_size() + plant.actuators().size() + 2 * plant.contacts().size();
}

Eigen::RowVectorXd signal_row(const model::MechanicalPlant& plant, std::size_t signal) {
  const std::size_t w = law_input_width(plant);
  const auto row = plant.output_row(signal);
  if (row.size() < w)
    throw std::invalid_argument("signal " + plant.signals().at(signal).name +
                                " is not a linear signal of the plant");
  Eigen::RowVectorXd r(static_cast<Eigen::Index>(w));
  for (std::size_t k = 0; k < w; ++k)
    r[static_cast<Eigen::Index>(k)] = row[k];
  return r;
}

Eigen::RowVectorXd state_row(const model::MechanicalPlant& plant, std::size_t i) {
  Eigen::RowVectorXd r =
      Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(law_input_width(plant)));
  r[static_cast<Eigen::Index>(i)] = 1;
  return r;
}

LinearLaw static_law(Eigen::MatrixXd Y, Eigen::RowVectorXd D) {
  LinearLaw l;
  l.A = Eigen::MatrixXd::Zero(0, 0);
  l.B = Eigen::MatrixXd::Zero(0, Y.rows());
  l.C = Eigen::MatrixXd::Zero(1, 0);
  l.D = std::move(D);
  l.Y = std::move(Y);
  return l;
}

}  // namespace ridelab::control
