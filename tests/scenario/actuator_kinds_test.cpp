// [actuator] kind = "piezo" and kind = "mr_damper" in scenario files: their keys read back from
// the shipped data/paper-piezo.toml and data/mr-damper.toml; every bad value names the file,
// the line and the dotted key (non-positive stroke, capacitance or limits, a hysteresis model
// without its parameters, an unknown kind or mounting); the CLI runs both files, records the
// demand beside the delivered force, draws them on one figure and exits 2 on a bad file; the
// MR damper, in closed loop on the paper's step, never gives more energy than it has taken.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::scenario {
namespace {

// Line numbers are part of the cases below: [actuator] is line 13, its keys from line 14.
const std::string kBase = R"(name = "t"
[simulation]
duration_s = 0.5
step_s = 1e-4
controller_rate_hz = 1000
[road]
kind = "bump"
height_m = 0.05
speed_m_per_s = 10
[[controllers]]
name = "passive"
kind = "passive"
[actuator]
)";

// the stack of data/paper-piezo.toml, lines 14-20
const std::string kStack = R"(kind = "piezo"
blocked_force_N = 3000
free_stroke_m = 30e-6
capacitance_F = 5e-6
max_voltage_V = 150
min_voltage_V = -30
max_current_A = 0.3
)";

std::string temp_file(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_act_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ActuatorKinds, TheShippedFilesReadBack) {
  const Scenario p = read_scenario(test::source_path("data/paper-piezo.toml"));
  ASSERT_NE(p.actuator.get_if<control::PiezoSpec>(), nullptr);
  const control::PiezoSpec& pp = *p.actuator.get_if<control::PiezoSpec>();
  EXPECT_EQ(pp.blocked_force_N, 3000);
  EXPECT_EQ(pp.free_stroke_m, 30e-6);
  EXPECT_EQ(pp.capacitance_F, 5e-6);
  EXPECT_EQ(pp.min_voltage_V, -30);
  EXPECT_EQ(pp.max_current_A, 0.3);
  EXPECT_EQ(pp.hysteresis, control::PiezoHysteresis::bouc_wen);
  EXPECT_EQ(pp.hysteresis_beta, 0.0084);
  EXPECT_EQ(pp.preload_N, 1500);
  EXPECT_EQ(pp.tensile_limit_N, 300);
  const Scenario m = read_scenario(test::source_path("data/mr-damper.toml"));
  ASSERT_NE(m.actuator.get_if<control::MrDamperSpec>(), nullptr);
  EXPECT_TRUE(*m.actuator.get_if<control::MrDamperSpec>() ==
              control::MrDamperSpec{});  // the published set
  const Scenario s = read_scenario(
      temp_file("series.toml",
                kBase + kStack +
                    "mounting = \"series_spring\"\nspring_rate_N_per_m = 2e5\namplification = 20\n"
                    "bias_voltage_V = 0\nhysteresis = \"bouc_wen\"\nhysteresis_alpha = 0.2\n"
                    "hysteresis_beta = 0.01\nhysteresis_gamma = 0.005\nhysteresis_n = 2\n"));
  ASSERT_NE(s.actuator.get_if<control::PiezoSpec>(), nullptr);
  const control::PiezoSpec& sp = *s.actuator.get_if<control::PiezoSpec>();
  EXPECT_EQ(sp.mounting, control::PiezoMounting::series_spring);
  EXPECT_EQ(sp.spring_rate_N_per_m, 2e5);
  EXPECT_EQ(sp.amplification, 20);
  EXPECT_EQ(sp.bias_V(), 0);
  EXPECT_EQ(sp.hysteresis_gamma, 0.005);
  EXPECT_EQ(sp.hysteresis_n, 2);
}

struct BadCase {
  std::string text, field;
  int line;
  std::string needle;
};

TEST(ActuatorKinds, EveryErrorNamesItsKeyAndLine) {
  const auto with = [](const std::string& keys) { return kBase + keys; };
  const std::vector<BadCase> cases = {
      {with("kind = \"piezoelectric\"\n"), "actuator.kind", 14,
       "'piezoelectric' is not an actuator kind; expected ideal, semi_active, piezo or "
       "mr_damper"},
      {with("kind = \"piezo\"\n"), "actuator.blocked_force_N", 13,
       "is required: the stack's blocked force [N]"},
      {with("kind = \"piezo\"\nblocked_force_N = 3000\nfree_stroke_m = -3e-5\ncapacitance_F = "
            "5e-6\nmax_voltage_V = 150\nmax_current_A = 0.3\n"),
       "actuator.free_stroke_m", 16,
       "must be a finite number > 0 (the stack's stroke at zero "
       "force), got -3e-05"},
      {with("kind = \"piezo\"\nblocked_force_N = 3000\nfree_stroke_m = 3e-5\ncapacitance_F = "
            "0\nmax_voltage_V = 150\nmax_current_A = 0.3\n"),
       "actuator.capacitance_F", 17, "must be a finite number > 0"},
      {with("kind = \"piezo\"\nblocked_force_N = 3000\nfree_stroke_m = 3e-5\ncapacitance_F = "
            "5e-6\nmax_voltage_V = 150\nmax_current_A = -0.3\n"),
       "actuator.max_current_A", 19, "must be a finite number > 0"},
      {with("kind = \"piezo\"\nblocked_force_N = 3000\nfree_stroke_m = 3e-5\ncapacitance_F = "
            "5e-6\nmax_voltage_V = 0\nmax_current_A = 0.3\n"),
       "actuator.max_voltage_V", 18, "must be a finite number > 0"},
      {with(kStack + "amplification = 0\n"), "actuator.amplification", 21,
       "must be a finite number > 0 (the lever ratio; 1 = none), got 0"},
      {with(kStack + "bias_voltage_V = 200\n"), "actuator.bias_voltage_V", 21,
       "must lie within [min_voltage_V, max_voltage_V] = [-30, 150], got 200"},
      {with(kStack + "mounting = \"glued\"\n"), "actuator.mounting", 21,
       "'glued' is not one of parallel or series_spring"},
      {with(kStack + "mounting = \"series_spring\"\n"), "actuator.spring_rate_N_per_m", 13,
       "is required with mounting = \"series_spring\""},
      {with(kStack + "spring_rate_N_per_m = 1e5\n"), "actuator.spring_rate_N_per_m", 21,
       "applies only to mounting = \"series_spring\""},
      {with(kStack + "hysteresis = \"preisach\"\n"), "actuator.hysteresis", 21,
       "'preisach' is not one of none or bouc_wen"},
      {with(kStack + "hysteresis = \"bouc_wen\"\n"), "actuator.hysteresis_alpha", 13,
       "is required with hysteresis = \"bouc_wen\""},
      {with(kStack + "hysteresis = \"bouc_wen\"\nhysteresis_alpha = 0.1\nhysteresis_beta = 0.01\n"),
       "actuator.hysteresis_gamma", 13, "is required with hysteresis = \"bouc_wen\""},
      {with(kStack + "hysteresis = \"bouc_wen\"\nhysteresis_alpha = 0.1\nhysteresis_beta = "
                     "-0.01\nhysteresis_gamma = 0.005\n"),
       "actuator.hysteresis_gamma", 24, "must be > 0 for a bounded loop"},
      {with(kStack + "hysteresis_alpha = 0.1\n"), "actuator.hysteresis_alpha", 21,
       "applies only to hysteresis = \"bouc_wen\""},
      {with(kStack + "time_constant_s = 0.01\n"), "actuator.time_constant_s", 21, "unknown key"},
      {with(kStack + "max_force_N = 5000\n"), "actuator.max_force_N", 21, "unknown key"},
      // the MR damper
      {with("kind = \"mr_damper\"\nforce_scale = 0\n"), "actuator.force_scale", 15,
       "must be > 0, got 0"},
      {with("kind = \"mr_damper\"\nc0a_N_s_per_m = -2100\n"), "actuator.c0a_N_s_per_m", 15,
       "must be >= 0, got -2100"},
      {with("kind = \"mr_damper\"\nn = 0.5\n"), "actuator.n", 15, "must be a number in [1, 10]"},
      {with("kind = \"mr_damper\"\neta_per_s = nan\n"), "actuator.eta_per_s", 15,
       "must be a finite number, got nan"},
      {with("kind = \"mr_damper\"\ntracking = \"lqr\"\n"), "actuator.tracking", 15,
       "'lqr' is not a tracking law; expected \"clipped_optimal\""},
      {with("kind = \"mr_damper\"\nblocked_force_N = 3000\n"), "actuator.blocked_force_N", 15,
       "unknown key"},
      {with("kind = \"mr_damper\"\neta_per_s = 4.5e6\n"), "actuator.eta_per_s", 15,
       "must be at most 1e5"},
      {with("kind = \"mr_damper\"\nn = 1\n"), "actuator.n", 15,
       "= 1 needs its own gamma_per_m2 (the default is Spencer et al.'s for n = 2"},
      {with("kind = \"mr_damper\"\nn = 1\ngamma_per_m2 = 300\n"), "actuator.n", 15,
       "needs its own beta_per_m2"},
      {with(kStack + "bias_voltage_V = nan\n"), "actuator.bias_voltage_V", 21,
       "must be a finite number, got nan"},
      {with(kStack + "hysteresis = \"bouc_wen\"\nhysteresis_alpha = 1e300\nhysteresis_beta = "
                     "0.01\nhysteresis_gamma = 0.01\n"),
       "actuator.hysteresis_alpha", 22, "must be at most 10"},
      {with(kStack + "mounting = \"series_spring\"\nspring_rate_N_per_m = 1e-320\n"),
       "actuator.spring_rate_N_per_m", 22, "gives no force through it"},
      {with("kind = \"mr_damper\"\nc0a = 21\n"), "actuator.c0a", 15, "unknown key"},
      // the stack's mechanical limits
      {with(kStack + "preload_N = -1\n"), "actuator.preload_N", 21,
       "must be a finite number in [0, blocked_force_N] = [0, 3000]"},
      {with(kStack + "preload_N = 3001\n"), "actuator.preload_N", 21,
       "more than the blocked force overloads the stack before it moves), got 3001"},
      {with(kStack + "preload_N = nan\n"), "actuator.preload_N", 21,
       "must be a finite number, got nan"},
      {with(kStack + "tensile_limit_N = -5\n"), "actuator.tensile_limit_N", 21,
       "must be a finite number >= 0 (the tension the stack bears; 0 = none), got -5"},
      {with(kStack + "tensile_limit_N = inf\n"), "actuator.tensile_limit_N", 21,
       "must be a finite number"},
      {with("kind = \"mr_damper\"\npreload_N = 100\n"), "actuator.preload_N", 15, "unknown key"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.field + ": " + c.needle);
    const std::string path = temp_file("bad.toml", c.text);
    try {
      read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.field(), c.field) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      EXPECT_NE(e.message().find(c.needle), std::string::npos) << what;
      EXPECT_EQ(what, path + ":" + std::to_string(c.line) + ": " + c.field + ": " + e.message());
    }
  }
}

std::vector<std::vector<double>> read_csv(const std::filesystem::path& p,
                                          std::vector<std::string>& header) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');)
    header.push_back(h);
  std::vector<std::vector<double>> cols(header.size());
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (std::size_t i = 0; i < header.size() && std::getline(ls, v, ','); ++i)
      cols[i].push_back(std::stod(v));
  }
  return cols;
}

std::size_t at(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(ActuatorKinds, TheCliRunsThePiezoFileAndShowsDemandAgainstDelivered) {
  const auto out =
      std::filesystem::temp_directory_path() / ("ridelab_piezo_cli_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = test::run("simulate data/paper-piezo.toml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // the terminal: what the stack gave and what it drew
  for (const char* row :
       {"demand delivered (projection) [%]", "tracking error RMS [N]", "time at a limit [%]",
        "stack voltage peak [V]", "stack current peak [A]", "electrical energy supplied [J]"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row;
  std::vector<std::string> h;
  const auto cols = read_csv(out / "traces" / "fuzzy.csv", h);
  const auto& v = cols[at(h, "voltage_V")];
  const auto& i = cols[at(h, "current_A")];
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_GE(v[k], -30);
    EXPECT_LE(v[k], 150);
    EXPECT_LE(std::fabs(i[k]), 0.3 + 1e-9);
  }
  // the metrics, as JSON
  nlohmann::json j;
  std::ifstream(out / "metrics.json") >> j;
  const std::string dump = j.dump();
  for (const char* name :
       {"actuator_tracking_rms_N", "actuator_delivered_share", "actuator_at_limit_share",
        "electrical_energy_J", "actuator_voltage_peak_V"})
    EXPECT_NE(dump.find(name), std::string::npos) << name;
  // The stack's limits (control/piezo.hpp), from the trace's own deflection and force: through
  // the lever of 300 the stack moves deflection / 300 from rest, beyond its free stroke outside
  // +-15 um (30 um over the range, biased in the middle), and carries 1500 N + 300 x force (the
  // file's preload), overloaded outside [-300 N (its tensile limit), 3000 N (blocked force)].
  {
    const auto& x = cols[at(h, "deflection_m")];
    const auto& u = cols[at(h, "force_N")];
    double os = 0, ol = 0, peak = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      os += std::fabs(x[k] / 300) > 15e-6 ? 1 : 0;
      const double load = 1500 + 300 * u[k];
      ol += load < -300 || load > 3000 ? 1 : 0;
      peak = std::max(peak, std::fabs(x[k] / 300));
    }
    const double n = static_cast<double>(x.size());
    const auto& fz = j["systems"]["fuzzy"]["ride"];
    EXPECT_NEAR(fz["actuator_overstroke_share"].get<double>(), os / n, 2 / n);
    EXPECT_NEAR(fz["actuator_overload_share"].get<double>(), ol / n, 2 / n);
    EXPECT_NEAR(fz["actuator_stack_stroke_peak_m"].get<double>(), peak, 1e-12);
    // the suspension's 54 mm are 179 um at the stack: beyond for a large part of the step
    EXPECT_GT(os / n, 0.25);
    EXPECT_GT(ol / n, 0.25);
    EXPECT_GT(peak, 150e-6);
    EXPECT_LT(fz["actuator_stack_load_min_N"].get<double>(), -1e4);  // > 10 kN of tension
  }
  // said loudly: a warning line on the terminal, rows marked "!", and in the report
  for (const char* sys : {"passive", "fuzzy", "pid"})
    EXPECT_NE(r.out.find(std::string("warning: ") + sys +
                         ": the piezo stack is driven beyond its limits"),
              std::string::npos)
        << sys << "\n"
        << r.out;
  for (const char* row : {"stack beyond free stroke [% of time]", "stack overloaded [% of time]",
                          "stack stroke peak [m]", "stack load min..max [N]"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row;
  // the force figure: delivered and demanded
  std::ifstream dat(out / "figures" / "fuzzy_force.dat");
  std::string first;
  std::getline(dat, first);
  EXPECT_EQ(std::count(first.begin(), first.end(), ','), 2) << first;
  std::stringstream html;
  html << std::ifstream(out / "report.html").rdbuf();
  EXPECT_NE(html.str().find("demanded (- -) and delivered (-)"), std::string::npos);
  EXPECT_NE(html.str().find("a piezo stack"), std::string::npos);
  EXPECT_NE(html.str().find("Warning: fuzzy: the piezo stack is driven beyond its limits"),
            std::string::npos);
  EXPECT_NE(html.str().find("stack over its limits</span>"), std::string::npos);
  std::filesystem::remove_all(out);

  // a gentle road (a 0.5 mm bump) through the same stack and lever: within its limits, the
  // shares 0 and no warning; and the load is the default preload (half the blocked force)
  // plus 300 times the force
  std::string gentle_text = kBase + kStack + "amplification = 300\n";
  gentle_text.replace(gentle_text.find("height_m = 0.05"), 15, "height_m = 0.0005");
  const std::string gentle = temp_file("gentle_piezo.toml", gentle_text);
  const auto g = test::run("simulate " + gentle + " --no-figures --out " + out.string());
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(g.out.find("driven beyond its limits"), std::string::npos) << g.out;
  {
    nlohmann::json gj;
    std::ifstream(out / "metrics.json") >> gj;
    const auto& p = gj["systems"]["passive"]["ride"];
    EXPECT_EQ(p["actuator_overstroke_share"].get<double>(), 0);
    EXPECT_EQ(p["actuator_overload_share"].get<double>(), 0);
    EXPECT_GT(p["actuator_stack_stroke_peak_m"].get<double>(), 0);
    EXPECT_LT(p["actuator_stack_stroke_peak_m"].get<double>(), 15e-6);
    std::vector<std::string> gh;
    const auto gc = read_csv(out / "traces" / "passive.csv", gh);
    const auto& load = gc[at(gh, "stack_load_N")];
    const auto& force = gc[at(gh, "force_N")];
    for (std::size_t k = 0; k < load.size(); ++k)
      EXPECT_NEAR(load[k], 1500 + 300 * force[k], 1e-6 * (1 + std::fabs(load[k])));
  }
  std::filesystem::remove_all(out);
  // a bad limit on the command line's file: exit 2, file, line and key
  const std::string preload =
      temp_file("preload_piezo.toml", kBase + kStack + "preload_N = 4000\n");
  const auto pl = test::run("simulate " + preload + " --no-figures");
  EXPECT_EQ(pl.code, 2);
  EXPECT_NE(pl.err.find(preload + ":21: actuator.preload_N: must be a finite number in [0, "
                                  "blocked_force_N]"),
            std::string::npos)
      << pl.err;

  const std::string bad =
      temp_file("bad_piezo.toml", kBase + kStack + "hysteresis = \"bouc_wen\"\n");
  const auto b = test::run("simulate " + bad + " --no-figures");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find(bad + ":13: actuator.hysteresis_alpha: is required"), std::string::npos)
      << b.err;
  const std::string neg = temp_file(
      "neg_piezo.toml", kBase +
                            "kind = \"piezo\"\nblocked_force_N = 3000\nfree_stroke_m = 0\n"
                            "capacitance_F = 5e-6\nmax_voltage_V = 150\nmax_current_A = 0.3\n");
  const auto n = test::run("simulate " + neg + " --no-figures");
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.err.find(neg + ":16: actuator.free_stroke_m: must be a finite number > 0"),
            std::string::npos)
      << n.err;
  // a stack so stiff at its output (no lever) that the held-force loop runs away: said so
  const std::string stiff = temp_file("stiff_piezo.toml", kBase + kStack);
  const auto s = test::run("simulate " + stiff + " --no-figures --out " + out.string());
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("the simulation diverged"), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("the piezo stack's stiffness at its output, 1e+08 N/m"), std::string::npos)
      << s.err;
  std::filesystem::remove_all(out);
  // a Bouc-Wen loop too steep to integrate: a clear error at once
  const std::string steep =
      temp_file("steep_piezo.toml",
                kBase + kStack +
                    "amplification = 300\nhysteresis = \"bouc_wen\"\n"
                    "hysteresis_alpha = 0.1\nhysteresis_beta = 1e6\nhysteresis_gamma = 1e6\n");
  const auto st = test::run("simulate " + steep + " --no-figures --out " + out.string());
  EXPECT_EQ(st.code, 2);
  EXPECT_NE(st.err.find("hysteresis is too steep to integrate"), std::string::npos) << st.err;
  std::filesystem::remove_all(out);
}

TEST(ActuatorKinds, TheMrDamperInClosedLoopNeverGivesMoreEnergyThanItTook) {
  // data/mr-damper.toml's car and step, three of its controllers, 2 s
  std::stringstream src;
  src << std::ifstream(test::source_path("data/mr-damper.toml")).rdbuf();
  std::string text = src.str();
  text = text.substr(0, text.find("[[controllers]]"));
  text.replace(text.find("duration_s = 5.0"), 16, "duration_s = 2.0");
  text +=
      "[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n"
      "[[controllers]]\nname = \"fuzzy\"\nkind = \"fuzzy\"\nfis = \"" +
      test::source_path("data/paper.fis") +
      "\"\n[[controllers]]\nname = \"sky\"\nkind = \"skyhook\"\nsky_damping_N_s_per_m = 8000\n";
  const std::string path = temp_file("mr.toml", text);
  const auto out =
      std::filesystem::temp_directory_path() / ("ridelab_mr_cli_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = test::run("simulate " + path + " --out " + out.string() + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("tracking error RMS [N]"), std::string::npos);
  // the frequency response has no exact form through a real actuator, even for "passive"
  const auto ex =
      test::run("response " + path + " --output body_accel_m_s2 --points 2 --method exact");
  EXPECT_EQ(ex.code, 2);
  EXPECT_NE(ex.err.find("the actuator is a mr_damper one, not an ideal force source"),
            std::string::npos)
      << ex.err;
  // a damper far too stiff to integrate: exit 2 at once, with the reason and the time
  std::string stiff_text = text;
  stiff_text.replace(stiff_text.find("force_scale = 1"), 15,
                     "beta_per_m2 = 3.63e10\ngamma_per_m2 = 3.63e10");
  const std::string stiff = temp_file("mr_stiff.toml", stiff_text);
  const auto s = test::run("simulate " + stiff + " --out " + out.string() + " --no-figures");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("at t = 0.001 s: the MR damper's model is too stiff to integrate"),
            std::string::npos)
      << s.err;
  for (const char* name : {"passive", "fuzzy", "sky"}) {
    SCOPED_TRACE(name);
    std::vector<std::string> h;
    const auto cols = read_csv(out / "traces" / (std::string(name) + ".csv"), h);
    const auto& u = cols[at(h, "force_N")];
    const auto& v = cols[at(h, "velocity_m_s")];
    const auto& cmd = cols[at(h, "command_voltage_V")];
    const auto& demand = cols[at(h, "demand_N")];
    double w = 0, lowest = 0;
    for (std::size_t k = 1; k < u.size(); ++k) {
      // the work the suspension did on the damper (F = -u): the held force over the period
      w += -u[k - 1] * 0.5 * (v[k - 1] + v[k]) * 1e-3;
      lowest = std::min(lowest, w);
      EXPECT_TRUE(cmd[k] == 0 || cmd[k] == 2.25) << cmd[k];
      // the clipped-optimal law, sample by sample
      EXPECT_EQ(cmd[k], (demand[k] - u[k]) * u[k] > 0 ? 2.25 : 0.0) << k;
    }
    EXPECT_GT(w, 0);
    EXPECT_GE(lowest, -1e-3 * w);
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace ridelab::scenario
