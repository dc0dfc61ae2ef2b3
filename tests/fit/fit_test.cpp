// `ridelab fit` (fit/fit.hpp): the fitter recovers a configuration from cells ridelab itself made,
// its residual report is (value - target) / |target| cell by cell, the structural alternatives
// are told apart, and bad specs are clear errors.
#include <gtest/gtest.h>

#include <cmath>

#include "ridelab/fit/fit.hpp"
#include "support/paths.hpp"

namespace ridelab::fit {
namespace {

std::string paper() {
  return test::source_path("data/paper.toml");
}

// Table 2 of the paper's PID made by ridelab with Kp = 5000 and a derivative filtered at 40 Hz:
// fitting Kp and the filter to its deflection and velocity peaks gets both back, every seed
// agreeing, and predicts the acceleration cells it was not fitted to.
TEST(Fit, RecoversAKnownConfigurationFromItsOwnCells) {
  const scenario::Scenario truth = scenario::read_scenario(
      paper(), {{"controllers.pid.kp", "5000"}, {"controllers.pid.derivative_filter_hz", "40"}});
  const auto cells = cells_of(truth, "pid");
  FitSpec spec;
  spec.scenario_path = paper();
  spec.system = "pid";
  spec.fit = parse_cells("deflection.max,deflection.min,velocity.max,velocity.min", true);
  spec.predict = parse_cells("acceleration.min,acceleration.width,deflection.reduction", true);
  for (const auto* list : {&spec.fit, &spec.predict})
    for (const Cell& c : *list)
      spec.targets[c.name()] = cells.at(c.name());
  spec.parameters = {parse_parameter("controllers.pid.kp=500:50000:log"),
                     parse_parameter("controllers.pid.derivative_filter_hz=5:500:log")};
  spec.seeds = 3;
  spec.generations = 40;
  spec.population = 16;
  const FitResult r = run_fit(spec);
  ASSERT_EQ(r.alternatives.size(), 1u);
  const auto& a = r.alternatives[0];
  EXPECT_NEAR(a.x[0], 5000, 5000 * 0.01);
  EXPECT_NEAR(a.x[1], 40, 40 * 0.02);
  EXPECT_LT(a.fit_rms, 1e-3);
  EXPECT_LT(a.predict_rms, 1e-2);  // cells it never saw
  EXPECT_TRUE(a.unique) << "spread " << a.spread;
  EXPECT_EQ(a.parameters.size(), 2u);
  EXPECT_EQ(r.fitted_cells, 4u);
}

// The residual of each cell is (value - target) / |target| of the cells the run gives, fitted
// and predicted marked; the stated configuration against the paper gives the residuals of
// `ridelab reproduce`'s comparison.
TEST(Fit, TheResidualReportIsCellByCell) {
  FitSpec spec;
  spec.scenario_path = paper();
  spec.system = "passive";
  spec.fit = parse_cells("velocity.max,deflection.min", false);
  spec.predict = parse_cells("deflection.max,acceleration.max", false);
  const FitResult r = run_fit(spec);
  const auto& a = r.alternatives[0];
  EXPECT_EQ(a.name, "as stated");
  const auto cells = cells_of(scenario::read_scenario(paper()), "passive");
  ASSERT_EQ(a.cells.size(), 4u);
  const double paper_values[4] = {1.003, -5.03e-2, 4.96e-2, 37.18};
  double sum = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const CellResult& c = a.cells[k];
    EXPECT_EQ(c.fitted, k < 2);
    EXPECT_EQ(c.target, paper_values[k]);
    EXPECT_EQ(c.value, cells.at(c.cell.name()));
    EXPECT_DOUBLE_EQ(c.residual, (c.value - c.target) / std::fabs(c.target));
    if (k < 2) sum += c.residual * c.residual;
  }
  EXPECT_DOUBLE_EQ(a.fit_rms, std::sqrt(sum / 2));
  EXPECT_NEAR(a.cells[0].residual, -0.0027, 0.0005);       // the passive velocity peak: 1.0003
  EXPECT_NEAR(a.cells[3].residual, 75 / 37.18 - 1, 1e-6);  // the exact t = 0+ spike
}

// How the acceleration is read: differencing the recorded relative velocity averages the t = 0+
// spike over one step (backward) or two (central), and a coarser record averages it more.
TEST(Fit, TheAccelerationReadOffTheVelocity) {
  const auto read = [&](const std::vector<scenario::Override>& o) {
    return cells_of(scenario::read_scenario(paper(), o), "passive").at("acceleration.max");
  };
  const double a0 = read({});
  const double ab = read({{"metrics.table2_acceleration", "\"backward\""}});
  const double ac = read({{"metrics.table2_acceleration", "\"central\""}});
  EXPECT_NEAR(a0, 75, 1e-9);
  EXPECT_GT(ab, 70);
  EXPECT_LT(ab, 75);
  EXPECT_LT(ac, ab);
  metrics::Table2Reading coarse;
  coarse.record_step_s = 0.01;
  EXPECT_EQ(metrics::recorded_every(coarse, 1000), 10u);
  EXPECT_LT(read({{"metrics.table2_acceleration", "\"central\""},
                  {"metrics.table2_record_step_s", "0.01"}}),
            ac);
  EXPECT_THROW(read({{"metrics.table2_acceleration", "\"forward\""}}), scenario::ScenarioError);
  EXPECT_THROW(read({{"metrics.table2_record_step_s", "-1"}}), scenario::ScenarioError);
}

TEST(Fit, BadSpecsAreClearErrors) {
  EXPECT_THROW(parse_cell("deflection"), std::invalid_argument);
  EXPECT_THROW(parse_cell("speed.max"), std::invalid_argument);
  EXPECT_THROW(parse_parameter("controllers.pid.kp=5:1"), std::invalid_argument);
  EXPECT_THROW(parse_parameter("controllers.pid.kp=0:1:log"), std::invalid_argument);
  EXPECT_THROW(parse_alternative(":road.kind=\"ramp\""), std::invalid_argument);
  FitSpec spec;
  spec.scenario_path = paper();
  spec.system = "nonesuch";
  spec.fit = parse_cells("deflection.max", true);
  EXPECT_THROW(run_fit(spec), std::invalid_argument);
  spec.system = "passive";
  spec.fit = parse_cells("deflection.reduction", true);  // passive has no reduction
  EXPECT_THROW(run_fit(spec), std::invalid_argument);
  spec.fit = parse_cells("deflection.max", true);
  spec.predict = parse_cells("deflection.max", true);  // fitted and predicted
  EXPECT_THROW(run_fit(spec), std::invalid_argument);
  spec.predict = {};
  // a derivative filter below 0 Hz at the low bound: refused before any run
  spec.parameters = {parse_parameter("controllers.pid.derivative_filter_hz=-10:10")};
  EXPECT_THROW(run_fit(spec), std::invalid_argument);
}

}  // namespace
}  // namespace ridelab::fit
