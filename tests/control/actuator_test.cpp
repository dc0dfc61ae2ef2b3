// The actuators (control/actuator.hpp, the kinds in control/actuator_spec.hpp): the registry's
// names against the variant, the semi-active damper's achievable set, row by row (ends, zero
// and tiny velocities, a soft end of 0), its lag on the damping coefficient against the closed
// form, the ideal kind unchanged, each kind's columns, and validation naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/field_error.hpp"

namespace {
using namespace ridelab;
using control::ActuatorSpec;
using control::IdealActuatorSpec;
using control::SemiActiveSpec;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Actuator, KindsByName) {
  EXPECT_EQ(control::actuator_kinds(),
            (std::vector<std::string>{"ideal", "semi_active", "piezo", "mr_damper"}));
  EXPECT_EQ(ActuatorSpec::semi_active(300, 4000).name(), "semi_active");
  EXPECT_EQ(ActuatorSpec{}.name(), "ideal");
  EXPECT_EQ(ActuatorSpec{control::PiezoSpec{}}.name(), "piezo");
  EXPECT_EQ(control::to_string(control::MrDamperSpec{}), "mr_damper");
  EXPECT_TRUE(ActuatorSpec{}.ideal());
  EXPECT_FALSE(ActuatorSpec::semi_active(300, 4000).ideal());
  EXPECT_FALSE(ActuatorSpec{IdealActuatorSpec{.max_force_N = 100}}.ideal());
  ASSERT_NE(ActuatorSpec::semi_active(300, 4000, 0.01).get_if<SemiActiveSpec>(), nullptr);
  EXPECT_EQ(ActuatorSpec::semi_active(300, 4000, 0.01).get_if<SemiActiveSpec>()->time_constant_s,
            0.01);
  EXPECT_EQ(ActuatorSpec{}.get_if<SemiActiveSpec>(), nullptr);
}

// Each kind declares its own columns: none for the exact ideal one, the tracking pair first for
// every other (the tracking metrics read them), then the kind's own.
TEST(Actuator, EachKindDeclaresItsColumns) {
  EXPECT_TRUE(control::make_actuator(ActuatorSpec{})->columns("front_", "").empty());
  const auto names = [](const ActuatorSpec& s) {
    std::vector<std::string> n;
    for (const auto& c : control::make_actuator(s)->columns("front_", "front actuator"))
      n.push_back(c.name);
    return n;
  };
  const std::vector<std::string> tracking = {"front_demand_N", "front_at_limit"};
  EXPECT_EQ(names(IdealActuatorSpec{.time_constant_s = 0.01}), tracking);
  EXPECT_EQ(names(ActuatorSpec::semi_active(300, 4000)), tracking);
  const auto mr = names(control::MrDamperSpec{});
  ASSERT_EQ(mr.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(mr.begin(), mr.begin() + 2), tracking);
  const auto cols = control::make_actuator(ActuatorSpec::semi_active(300, 4000))
                        ->columns("rear_", "rear actuator");
  EXPECT_EQ(cols[0].label, "force the controller demanded (rear actuator)");
  EXPECT_EQ(cols[1].unit, "-");
  // nothing to say of a divergence but for a stiff stack
  EXPECT_EQ(control::make_actuator(ActuatorSpec{})->divergence_note(1000), "");
}

struct ClipRow {
  double c_min, c_max;
  double demanded, v;  // N, m/s (V1 - V2)
  double delivered;    // N
};

TEST(SemiActiveDamper, DeliversTheNearestDissipativeForce) {
  const ClipRow rows[] = {
      // v > 0: u in [-c_max v, -c_min v] = [-400, -30]
      {300, 4000, -100, 0.1, -100},  // inside: exactly the demand
      {300, 4000, -400, 0.1, -400},  // the ends are achievable
      {300, 4000, -30, 0.1, -30},
      {300, 4000, -1000, 0.1, -400},  // beyond the hard end: c_max
      {300, 4000, 50, 0.1, -30},      // pushing with the motion: the soft end
      {300, 4000, 0, 0.1, -30},       // nothing asked: the soft end still damps
      // v < 0: [30, 400]
      {300, 4000, 100, -0.1, 100},
      {300, 4000, 1000, -0.1, 400},
      {300, 4000, -50, -0.1, 30},
      // v = 0: only 0
      {300, 4000, 500, 0, 0},
      {300, 4000, -500, 0, 0},
      // a damper that can go to zero
      {0, 4000, 50, 0.1, 0},
      {0, 4000, -50, 0.1, -50},
      // a fixed damper
      {2000, 2000, 0, -0.05, 100},
      // tiny velocities: no overflow, no NaN
      {300, 4000, -1, 1e-300, -4000 * 1e-300},
      {300, 4000, 1, -1e-300, 4000 * 1e-300},
  };
  for (const auto& r : rows) {
    control::SemiActiveDamper a(SemiActiveSpec{r.c_min, r.c_max});
    const double u = a.apply(r.demanded, {0, r.v}, 1e-3);
    EXPECT_DOUBLE_EQ(u, r.delivered)
        << "[" << r.c_min << ", " << r.c_max << "] demanded " << r.demanded << " at v " << r.v;
    EXPECT_FALSE(u == 0 && std::signbit(u)) << "no -0";
  }
}

TEST(SemiActiveDamper, EveryForceIsDissipativeAndWithinTheRange) {
  std::mt19937_64 rng(2005);
  std::uniform_real_distribution<double> force(-5000, 5000), velocity(-1, 1);
  control::SemiActiveDamper a(SemiActiveSpec{300, 4000});
  for (int i = 0; i < 10000; ++i) {
    const double d = force(rng), v = velocity(rng);
    const double u = a.apply(d, {0, v}, 1e-3);
    EXPECT_LE(u * v, 0);
    EXPECT_GE(std::fabs(u), 300 * std::fabs(v) * (1 - 1e-15));
    EXPECT_LE(std::fabs(u), 4000 * std::fabs(v) * (1 + 1e-15));
    // the nearest: either the demand, or an end with the demand beyond it
    if (u != d) {
      const bool at_hard = std::fabs(u + 4000 * v) <= 1e-12 * std::fabs(u);
      const bool at_soft = std::fabs(u + 300 * v) <= 1e-12 * std::fabs(u) + 1e-300;
      EXPECT_TRUE(at_hard || at_soft) << d << " at " << v << " gave " << u;
      if (at_hard) {
        EXPECT_GT(std::fabs(d), std::fabs(u));
      }
    }
  }
}

TEST(SemiActiveDamper, TheLagIsOnTheDampingCoefficient) {
  const double tau = 0.01, dt = 1e-3, v = 0.1;
  control::SemiActiveDamper a(SemiActiveSpec{300, 4000, tau});
  EXPECT_EQ(a.damping_N_s_per_m(), 300);  // starts soft
  // asking for the hard end from the soft one: c approaches 4000 as 4000 - 3700 e^{-t/tau}
  for (int k = 1; k <= 30; ++k) {
    const double u = a.apply(-1e6, {0, v}, dt);
    const double c = 4000 - 3700 * std::exp(-k * dt / tau);
    EXPECT_NEAR(a.damping_N_s_per_m(), c, 1e-9 * c) << k;
    EXPECT_NEAR(u, -c * v, 1e-9 * c * v) << k;
  }
  // at v = 0 the force is 0 and the coefficient keeps going towards its target
  const double before = a.damping_N_s_per_m();
  EXPECT_EQ(a.apply(123, {0, 0}, dt), 0);
  EXPECT_GT(a.damping_N_s_per_m(), before);
  EXPECT_LT(a.damping_N_s_per_m(), 4000);
  // the force stays dissipative when v reverses: the lagged coefficient times the new v
  const double c = a.damping_N_s_per_m();
  const double u = a.apply(-1e6, {0, -v}, dt);  // asks for pushing with the motion: the soft end
  EXPECT_GT(u, 0);
  EXPECT_NEAR(u, a.damping_N_s_per_m() * v, 1e-12);
  EXPECT_LT(a.damping_N_s_per_m(), c);  // on its way down to 300
  a.reset();
  EXPECT_EQ(a.damping_N_s_per_m(), 300);
}

TEST(IdealActuator, IgnoresTheMotion) {
  const IdealActuatorSpec s{.time_constant_s = 0.01, .max_force_N = 100};
  control::IdealActuator with(s), without(s);
  for (int k = 0; k < 20; ++k) {
    const double d = k % 3 == 0 ? 500 : -70;
    EXPECT_EQ(with.apply(d, {0.01 * k, 0.3 * k - 2}, 1e-3), without.apply(d, {}, 1e-3)) << k;
  }
  const auto exact = control::make_actuator(ActuatorSpec{});
  EXPECT_EQ(exact->apply(-1234.5, {0, 0.7}, 1e-3), -1234.5);  // pushes with the motion too
  EXPECT_FALSE(exact->limited());
}

struct SpecRow {
  ActuatorSpec spec;
  const char* field;
  const char* says;
};

TEST(Actuator, ValidationNamesTheField) {
  const SpecRow rows[] = {
      {ActuatorSpec::semi_active(5000, 4000), "damping_min_N_s_per_m", "must not exceed"},
      {ActuatorSpec::semi_active(-1, 4000), "damping_min_N_s_per_m", "got -1"},
      {ActuatorSpec::semi_active(kNan, 4000), "damping_min_N_s_per_m", "got nan"},
      {ActuatorSpec::semi_active(300, kInf), "damping_max_N_s_per_m", "got inf"},
      {ActuatorSpec::semi_active(300, kNan), "damping_max_N_s_per_m", "got nan"},
      {ActuatorSpec::semi_active(0, 0), "damping_max_N_s_per_m", "got 0"},
      {ActuatorSpec::semi_active(300, 4000, -0.01), "time_constant_s", "must be >= 0"},
      {ActuatorSpec::semi_active(300, 4000, kNan), "time_constant_s", "got nan"},
      {IdealActuatorSpec{.max_force_N = 0}, "max_force_N", "must be > 0"},
      {IdealActuatorSpec{.rate_limit_N_per_s = -1}, "rate_limit_N_per_s", "must be > 0"},
      {IdealActuatorSpec{.time_constant_s = -1}, "time_constant_s", "must be >= 0"},
  };
  for (const auto& r : rows) {
    try {
      const auto a = control::make_actuator(r.spec);
      ADD_FAILURE() << r.field << ": accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), r.field);
      EXPECT_NE(e.message().find(r.says), std::string::npos) << e.message();
    }
  }
  EXPECT_NO_THROW(ActuatorSpec::semi_active(0, 1, 0.02).validate());
}

}  // namespace
