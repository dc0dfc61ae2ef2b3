// The hybrid controllers against their parts.
#include <gtest/gtest.h>

#include "ridelab/control/hybrid.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/sim/simulate.hpp"
#include "support/paths.hpp"

namespace ridelab::control {
namespace {

std::shared_ptr<const fuzzy::Engine> engine(const char* file) {
  return std::make_shared<const fuzzy::Engine>(
      fuzzy::read_fis_file(test::source_path(std::string("data/") + file)));
}

std::vector<double> forces(Controller& c) {
  sim::SimConfig cfg;
  cfg.duration_s = 1.0;
  return sim::simulate({}, road::Step{-0.1, 0}, c, {}, cfg).force_N;
}

TEST(Hybrid, BlendAtTheEndsIsItsParts) {
  const auto fis = engine("paper.fis");
  Fuzzy fz(fis, {});
  Pid pid({});
  Blend all_fuzzy(std::make_unique<Fuzzy>(fis, FuzzyMapping{}), std::make_unique<Pid>(PidGains{}),
                  {1.0, 1.0, 0.05});
  Blend all_pid(std::make_unique<Fuzzy>(fis, FuzzyMapping{}), std::make_unique<Pid>(PidGains{}),
                {0.0, 0.0, 0.05});
  EXPECT_EQ(forces(all_fuzzy), forces(fz));
  EXPECT_EQ(forces(all_pid), forces(pid));
}

TEST(Hybrid, BlendWeightFollowsTheTravel) {
  const auto fis = engine("paper.fis");
  Blend b(std::make_unique<Fuzzy>(fis, FuzzyMapping{}), std::make_unique<Pid>(PidGains{}),
          {0.2, 0.8, 0.04});
  Fuzzy fz(fis, {});
  Pid pid({});
  for (double d : {0.0, 0.01, 0.02, 0.04, 0.09}) {
    Measurement m;
    m.deflection_m = d;
    m.velocity_m_per_s = 0.3;
    b.reset();
    pid.reset();
    const double w = 0.2 + 0.6 * std::min(d / 0.04, 1.0);
    EXPECT_NEAR(b.force_N(m, 1e-3), w * fz.force_N(m, 1e-3) + (1 - w) * pid.force_N(m, 1e-3), 1e-9)
        << d;
  }
  EXPECT_THROW(BlendWeights({0.2, 1.2, 0.04}).validate(), std::invalid_argument);
}

TEST(Hybrid, FuzzyPidWithoutRangesIsThePid) {
  FuzzyPid fp(engine("gain-schedule.fis"), PidGains{}, {0.0, 0.0, 0.0, {20, 1}});
  Pid pid({});
  const auto a = forces(fp), b = forces(pid);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], 1e-9 * (1 + std::fabs(b[i])));
}

TEST(Hybrid, FuzzyPidSchedulesTheGains) {
  // at a large error the schedule raises Kp (rule: e is P, de is Z -> dKp is P)
  FuzzyPid fp(engine("gain-schedule.fis"), PidGains{1000, 0, 0}, {0.5, 0.0, 0.0, {20, 1}});
  Measurement m;
  m.deflection_m = -0.05;  // e = 0.05, scaled to 1: the FIS's "P"
  const double u = fp.force_N(m, 1e-3);
  EXPECT_GT(u, 1000 * 0.05 * 1.2);  // more than the base Kp gives
  EXPECT_THROW(FuzzyPid(engine("paper.fis"), PidGains{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace ridelab::control
