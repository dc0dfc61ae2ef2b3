#pragma once
// The classical Runge-Kutta step for a linear plant, as a matrix recurrence.
//
// For x' = A x + B u + E [W; W'] with the forces u held over the step, one RK4 step is a linear
// map of the state, the forces and the road at the three stage times t, t + h/2 and t + h:
//   x+ = R x + C_u u + sum over stages s and contacts j of (C_W[s,j] W_j(t_s) + C_W'[s,j]
//   W'_j(t_s)).
// The coefficients are taken from Boost.Odeint's runge_kutta4 itself, by stepping unit inputs
// through the plant's equations once; each step is then one small matrix-vector product
// instead of four derivative evaluations in series (the same method and order, rounding aside;
// the test holds it to odeint's stepping within 1e-12).
#include <array>
#include <cstddef>
#include <vector>

#include "ridelab/model/plant.hpp"

namespace ridelab::sim {

class LinearRk4 {
 public:
  /// The plant must be linear (plant.linear() != nullptr); throws std::invalid_argument else.
  LinearRk4(const model::Plant& plant, double h);

  /// One step of length h from x (size states), the forces (size actuators) and the road of
  /// each contact at the step's start, middle and end (`road[s][j]`: stage s, contact j).
  void step(double* x, const double* forces_N,
            const std::array<const model::RoadInput*, 3>& road) const noexcept {
    const model::RoadInput* at[3] = {road[0], road[1], road[2]};
    dispatch<false>(x, forces_N, at, 1);
  }

  /// `steps` steps of length h in a row with the forces held (one controller period), the same
  /// numbers as as many step() calls: `road` holds each contact's road at the 2 steps + 1 stage
  /// times, `road[p * contacts() + j]` at t0 + p h / 2 for contact j (point 2k + 2, step k's
  /// end, is step k + 1's start). The state stays in registers between the steps, and a
  /// period whose road rates are all zero (a step, a held height) skips their columns: each of
  /// those terms is a coefficient times +-0, which leaves a sum started at +0 unchanged (under
  /// round to nearest such a sum is never -0), so the bits are those of the full product.
  void steps(double* x, const double* forces_N, const model::RoadInput* road,
             std::size_t steps) const noexcept {
    const model::RoadInput* at[3] = {road, road + c_, road + 2 * c_};
    bool rates = false;
    for (std::size_t p = 0; p < (2 * steps + 1) * c_; ++p)
      rates |= road[p].rate_m_per_s != 0;
    if (rates)
      dispatch<true>(x, forces_N, at, steps);
    else
      dispatch<true, false>(x, forces_N, at, steps);
  }

  static constexpr std::size_t kMaxWidth = 96;

  std::size_t states() const noexcept { return n_; }
  std::size_t actuators() const noexcept { return m_; }
  std::size_t contacts() const noexcept { return c_; }

 private:
  enum class Shape { quarter_car, quarter_car_cargo, half_car, half_car_cargo, other };
  // The sizes as template arguments for the vehicles ridelab has: the loops unroll. `Stride`:
  // `at` advances 2 contacts() per step (steps()), or the three pointers are separate (step()).
  template <bool Stride, bool Rates = true>
  void dispatch(double* x, const double* u, const model::RoadInput* const (&at)[3],
                std::size_t steps) const noexcept {
    switch (shape_) {
      case Shape::quarter_car:
        return steps_sized<4, 1, 1, Stride, Rates>(x, u, at, steps);
      case Shape::quarter_car_cargo:
        return steps_sized<6, 1, 1, Stride, Rates>(x, u, at, steps);
      case Shape::half_car:
        return steps_sized<8, 2, 2, Stride, Rates>(x, u, at, steps);
      case Shape::half_car_cargo:
        return steps_sized<10, 2, 2, Stride, Rates>(x, u, at, steps);
      case Shape::other:
        return steps_sized<0, 0, 0, Stride, Rates>(x, u, at, steps);
    }
  }
  // N == 0: the sizes at run time
  template <std::size_t N, std::size_t M, std::size_t C, bool Stride, bool Rates>
  void steps_sized(double* x, const double* u, const model::RoadInput* const (&at)[3],
                   std::size_t steps) const noexcept;
  std::size_t n_ = 0, m_ = 0, c_ = 0, width_ = 0;
  std::vector<double> g_;  // n x width, column-major over [x; u; (W, W') per stage, contact]
  Shape shape_ = Shape::other;
};

template <std::size_t N, std::size_t M, std::size_t C, bool Stride, bool Rates>
void LinearRk4::steps_sized(double* x, const double* u, const model::RoadInput* const (&at)[3],
                            std::size_t steps) const noexcept {
  const std::size_t n = N ? N : n_, m = N ? M : m_, c = N ? C : c_;
  double state[kMaxWidth];
  for (std::size_t i = 0; i < n; ++i)
    state[i] = x[i];
  for (std::size_t k = 0; k < steps; ++k) {
    // column-major: each input's column over the states is contiguous, so the states update
    // side by side (vectorised across rows, no long dependency chain per row)
    const double* g = g_.data();
    double next[kMaxWidth];
    for (std::size_t i = 0; i < n; ++i)
      next[i] = 0;
    const auto add = [&](double input) {
      for (std::size_t i = 0; i < n; ++i)
        next[i] += g[i] * input;
      g += n;
    };
    for (std::size_t j = 0; j < n; ++j)
      add(state[j]);
    for (std::size_t j = 0; j < m; ++j)
      add(u[j]);
    const std::size_t offset = Stride ? 2 * k * c : 0;
    for (std::size_t st = 0; st < 3; ++st)
      for (std::size_t j = 0; j < c; ++j) {
        const model::RoadInput& r = at[st][offset + j];
        add(r.height_m);
        if constexpr (Rates)
          add(r.rate_m_per_s);
        else
          g += n;
      }
    for (std::size_t i = 0; i < n; ++i)
      state[i] = next[i];
  }
  for (std::size_t i = 0; i < n; ++i)
    x[i] = state[i];
}

/// `q` steps of a LinearRk4 with the forces held, composed into one linear map:
///   x+ = sum over the forces, the road points and then the states of their coefficient times
///   their value,
/// one product per call instead of q products in series. The coefficients are the stepped
/// recurrence's own response to each unit input (LinearRk4::steps from a unit state, force,
/// height or rate), so the map is the same q RK4 steps; only the rounding differs, because the
/// sum is taken in another order (the test holds it to the stepping within 1e-13 of each
/// state's scale). A call's chain of dependent additions is the states' n, not q times n plus
/// the inputs', and the force and road terms do not wait for the state.
class HeldRk4 {
 public:
  HeldRk4(const LinearRk4& rk4, std::size_t q);

  /// The q steps from x, with `road` as LinearRk4::steps takes it ((2 q + 1) contacts points).
  /// Points whose rates are all +-0 skip those columns: each such term is a coefficient times
  /// +-0, and the sum starts at +0, so no bit changes.
  void apply(double* x, const double* forces_N, const model::RoadInput* road) const noexcept {
    bool rates = false;
    for (std::size_t p = 0; p < points_ * c_; ++p)
      rates |= road[p].rate_m_per_s != 0;
    switch (n_) {
      case 4:
        return rates ? apply_sized<4, true>(x, forces_N, road)
                     : apply_sized<4, false>(x, forces_N, road);
      case 6:
        return rates ? apply_sized<6, true>(x, forces_N, road)
                     : apply_sized<6, false>(x, forces_N, road);
      case 8:
        return rates ? apply_sized<8, true>(x, forces_N, road)
                     : apply_sized<8, false>(x, forces_N, road);
      case 10:
        return rates ? apply_sized<10, true>(x, forces_N, road)
                     : apply_sized<10, false>(x, forces_N, road);
      default:
        return rates ? apply_sized<0, true>(x, forces_N, road)
                     : apply_sized<0, false>(x, forces_N, road);
    }
  }

  std::size_t steps() const noexcept { return q_; }

 private:
  // N == 0: the size at run time
  template <std::size_t N, bool Rates>
  void apply_sized(double* x, const double* u, const model::RoadInput* road) const noexcept;
  std::size_t n_ = 0, m_ = 0, c_ = 0, q_ = 0, points_ = 0;
  // n x (m + 2 points c + n), column-major: the forces, each road point's (height, rate) per
  // contact, then the states
  std::vector<double> g_;
};

template <std::size_t N, bool Rates>
void HeldRk4::apply_sized(double* x, const double* u, const model::RoadInput* road) const noexcept {
  const std::size_t n = N ? N : n_;
  double next[LinearRk4::kMaxWidth];
  for (std::size_t i = 0; i < n; ++i)
    next[i] = 0;
  const double* g = g_.data();
  const auto add = [&](double input) {
    for (std::size_t i = 0; i < n; ++i)
      next[i] += g[i] * input;
    g += n;
  };
  for (std::size_t j = 0; j < m_; ++j)
    add(u[j]);
  for (std::size_t p = 0; p < points_ * c_; ++p) {
    add(road[p].height_m);
    if constexpr (Rates)
      add(road[p].rate_m_per_s);
    else
      g += n;
  }
  for (std::size_t j = 0; j < n; ++j)
    add(x[j]);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = next[i];
}

}  // namespace ridelab::sim
