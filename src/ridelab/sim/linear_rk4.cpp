#include "ridelab/sim/linear_rk4.hpp"

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <stdexcept>

namespace ridelab::sim {

LinearRk4::LinearRk4(const model::Plant& plant, double h) {
  if (!plant.linear()) throw std::invalid_argument("LinearRk4 needs a linear plant");
  n_ = plant.state_size();
  m_ = plant.actuators().size();
  c_ = plant.contacts().size();
  width_ = n_ + m_ + 6 * c_;
  if (width_ > kMaxWidth) throw std::invalid_argument("LinearRk4: plant too large");
  using State = std::vector<double>;
  // One odeint RK4 step from t = 0 with the given state, forces and road at the stage times.
  auto step = [&](State x, const std::vector<double>& u,
                  const std::vector<std::vector<model::RoadInput>>& road) {
    boost::numeric::odeint::runge_kutta4<State> rk4;
    auto rhs = [&](const State& s, State& ds, double tt) {
      const std::size_t stage = tt < h / 4 ? 0 : (tt < 3 * h / 4 ? 1 : 2);
      ds.resize(n_);
      plant.derivatives(s.data(), u.data(), road[stage].data(), ds.data());
    };
    rk4.do_step(rhs, x, 0.0, h);
    return x;
  };
  const std::vector<double> no_force(m_, 0.0);
  const std::vector<std::vector<model::RoadInput>> flat(3, std::vector<model::RoadInput>(c_));
  g_.assign(n_ * width_, 0.0);
  const auto set_column = [&](std::size_t col, const State& v) {
    for (std::size_t i = 0; i < n_; ++i)
      g_[col * n_ + i] = v[i];
  };
  for (std::size_t k = 0; k < n_; ++k) {
    State e(n_, 0.0);
    e[k] = 1;
    set_column(k, step(e, no_force, flat));
  }
  for (std::size_t k = 0; k < m_; ++k) {
    std::vector<double> u = no_force;
    u[k] = 1;
    set_column(n_ + k, step(State(n_, 0.0), u, flat));
  }
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t j = 0; j < c_; ++j) {
      auto road = flat;
      road[s][j].height_m = 1;
      set_column(n_ + m_ + 2 * (s * c_ + j), step(State(n_, 0.0), no_force, road));
      road[s][j] = {0.0, 1.0};
      set_column(n_ + m_ + 2 * (s * c_ + j) + 1, step(State(n_, 0.0), no_force, road));
    }
  const auto sizes = [&](std::size_t n, std::size_t m, std::size_t c) {
    return n_ == n && m_ == m && c_ == c;
  };
  if (sizes(4, 1, 1))
    shape_ = Shape::quarter_car;
  else if (sizes(6, 1, 1))
    shape_ = Shape::quarter_car_cargo;
  else if (sizes(8, 2, 2))
    shape_ = Shape::half_car;
  else if (sizes(10, 2, 2))
    shape_ = Shape::half_car_cargo;
  else
    shape_ = Shape::other;
}

HeldRk4::HeldRk4(const LinearRk4& rk4, std::size_t q)
    : n_(rk4.states()), m_(rk4.actuators()), c_(rk4.contacts()), q_(q), points_(2 * q + 1) {
  if (q == 0) throw std::invalid_argument("HeldRk4 needs at least one step");
  const std::size_t width = m_ + 2 * points_ * c_ + n_;
  g_.assign(n_ * width, 0.0);
  std::vector<double> x(n_), u(m_);
  std::vector<model::RoadInput> road(points_ * c_);
  std::size_t col = 0;
  // the response of the q stepped steps to one unit input, all others +0
  const auto respond = [&] {
    std::fill(x.begin(), x.end(), 0.0);
    rk4.steps(x.data(), u.data(), road.data(), q);
    std::copy(x.begin(), x.end(), g_.begin() + static_cast<std::ptrdiff_t>(col * n_));
    ++col;
  };
  for (std::size_t j = 0; j < m_; ++j) {
    u[j] = 1;
    respond();
    u[j] = 0;
  }
  for (std::size_t p = 0; p < points_ * c_; ++p) {
    road[p] = {1.0, 0.0};
    respond();
    road[p] = {0.0, 1.0};
    respond();
    road[p] = {};
  }
  for (std::size_t j = 0; j < n_; ++j) {
    std::fill(x.begin(), x.end(), 0.0);
    x[j] = 1;
    rk4.steps(x.data(), u.data(), road.data(), q);
    std::copy(x.begin(), x.end(), g_.begin() + static_cast<std::ptrdiff_t>(col * n_));
    ++col;
  }
}

}  // namespace ridelab::sim
