// The packaging engineer's analyses as a user runs them: `ridelab analyze` writing the PSD, SRS
// and FDS CSVs and a folder of everything, its bad options (exit 2, the option named), the
// scenario keys of [metrics], and `ridelab simulate` on the truck showing the block, the JSON
// section, the CSVs and the figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::write_temp;

// 60 s at 1 kHz: Gaussian noise of 0.05 g RMS and a 2 g, 10 ms half-sine shock at 30 s.
std::string trace_csv(std::size_t rows = 60000, double dt = 1e-3) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.05 * 9.80665);
  std::string s = "t_s,a\n";
  char buf[64];
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) * dt;
    double a = noise(rng);
    if (t >= 30 && t < 30.01) a += 2 * 9.80665 * std::sin(M_PI * (t - 30) / 0.01);
    std::snprintf(buf, sizeof buf, "%.6f,%.6g\n", t, a);
    s += buf;
  }
  return s;
}

const std::string& trace() {
  static const std::string path = write_temp("ridelab_cargo_trace.csv", trace_csv());
  return path;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

TEST(CargoCli, AnalyzeWritesThePsdSrsAndFdsCsvs) {
  const Result psd = run("analyze " + trace() + " --column a --psd");
  ASSERT_EQ(psd.code, 0) << psd.err;
  const auto p = lines(psd.out);
  ASSERT_GT(p.size(), 100u);
  EXPECT_EQ(p[0], "frequency_hz,psd_g2_per_hz");
  // white noise of 0.05 g RMS over 0-500 Hz: 0.0025 / 500 = 5e-6 g^2/Hz
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double f = std::stod(p[i]), v = std::stod(p[i].substr(p[i].find(',') + 1));
    if (f > 50 && f < 450) sum += v, ++n;
  }
  EXPECT_NEAR(sum / static_cast<double>(n) / 5e-6, 1.0, 0.05);
  EXPECT_NE(psd.err.find("same damage"), std::string::npos) << psd.err;  // the summary

  const Result srs = run("analyze " + trace() + " --column a --srs --q 10 --from-hz 1 --to-hz 200");
  ASSERT_EQ(srs.code, 0) << srs.err;
  const auto s = lines(srs.out);
  EXPECT_EQ(s[0], "frequency_hz,srs_g,event_srs_g");
  EXPECT_NEAR(std::stod(s[1]), 1.0, 1e-9);
  EXPECT_NEAR(std::stod(s.back()), 200.0, 1e-6);
  // the 2 g, 10 ms half-sine dominates: its SRS peaks near 1.65 x 2 g about f T = 0.8 (80 Hz)
  double peak = 0, at = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double f = std::stod(s[i]), v = std::stod(s[i].substr(s[i].find(',') + 1));
    if (v > peak) peak = v, at = f;
  }
  EXPECT_GT(peak, 2.8);
  EXPECT_LT(peak, 3.6);
  EXPECT_GT(at, 50);
  EXPECT_LT(at, 120);

  const Result fds = run("analyze " + trace() + " --column a --fds --b 5");
  ASSERT_EQ(fds.code, 0) << fds.err;
  const auto d = lines(fds.out);
  EXPECT_EQ(d[0], "frequency_hz,damage,damage_dirlik");
  EXPECT_GT(d.size(), 50u);
  // b scales the damage: the same record at b = 8 does more damage above 1 g^b
  EXPECT_NE(run("analyze " + trace() + " --column a --fds --b 8").out, fds.out);

  // the default JSON carries the section
  const Result js = run("analyze " + trace() + " --column a");
  ASSERT_EQ(js.code, 0) << js.err;
  const auto j = nlohmann::json::parse(js.out);
  const auto& cp = j.at("cargo_protection");
  // 1-200 Hz holds 199/500 of the noise's mean square (0.0315 g), the shock adds its share
  EXPECT_GT(cp["psd"]["grms_g"].get<double>(), 0.0315);
  EXPECT_LT(cp["psd"]["grms_g"].get<double>(), 0.04);
  EXPECT_NEAR(cp["shock"]["largest"]["peak_g"].get<double>(), 2.0, 0.1);
  EXPECT_NEAR(cp["shock"]["largest"]["delta_v_m_s"].get<double>(), 2 * 2 * 9.80665 * 0.01 / M_PI,
              0.015);
  // one shock in a minute of Gaussian noise: far from Gaussian
  EXPECT_GT(cp["statistics"]["kurtosis"].get<double>(), 10);
  ASSERT_FALSE(cp["profiles"].empty());
  EXPECT_EQ(cp["profiles"][0]["name"], "astm-d4169-truck-al1");
  EXPECT_GT(cp["profiles"][0]["equivalent_test_time_s"].get<double>(), 0);
  // the worst event's own SRS: the half-sine's, about 1.65 x 2 g near 80 Hz (to 100 Hz by
  // default at 1 kHz)
  EXPECT_GT(cp["shock"]["event_srs_peak_g"].get<double>(), 2.8);
  EXPECT_LT(cp["shock"]["event_srs_peak_g"].get<double>(), 3.6);
}

TEST(CargoCli, AnalyzeOutWritesAFolderAndKeepsAUsersFolder) {
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_cargo_out_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Result r = run("analyze " + trace() + " --column a --profile astm-d4169-truck-al2 --out " +
                       dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"summary.json", "psd.csv", "srs.csv", "fds.csv", "moving_rms.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  ASSERT_EQ(j["cargo_protection"]["profiles"].size(), 1u);
  EXPECT_EQ(j["cargo_protection"]["profiles"][0]["name"], "astm-d4169-truck-al2");
  // ridelab's own folder may be replaced; a user's is not
  EXPECT_EQ(run("analyze " + trace() + " --column a --out " + dir.string()).code, 0);
  const fs::path mine = dir.string() + "_mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "mine";
  const Result refused = run("analyze " + trace() + " --column a --out " + mine.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_TRUE(fs::exists(mine / "notes.txt"));
  fs::remove_all(dir);
  fs::remove_all(mine);
}

// Without gnuplot: one line names the figures not drawn and why, not one line per figure.
TEST(CargoCli, AnalyzeWithoutGnuplotSaysSoOnOneLine) {
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_cargo_nognuplot_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Result r =
      run("analyze " + trace() + " --column a --out " + dir.string(), "", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ridelab: figures not drawn: 4 of 4 ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("gnuplot is not installed"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(CargoCli, BadOptionsExitTwoNamingTheOption) {
  const std::string short_trace =
      write_temp("ridelab_cargo_short.csv", trace_csv(40));  // shorter than one segment
  std::string uneven = "t_s,a\n";
  for (int i = 0; i < 200; ++i)
    uneven += std::to_string(i * 1e-3 + (i == 100 ? 4e-4 : 0)) + ",0.1\n";
  const std::string uneven_trace = write_temp("ridelab_cargo_uneven.csv", uneven);
  for (const auto& [args, want] : std::vector<std::pair<std::string, std::string>>{
           {short_trace + " --column a --psd", "--segment"},
           {trace() + " --column a --psd --segment 100000", "--segment"},
           {uneven_trace + " --column a --psd", "t_s must increase in equal steps"},
           {trace() + " --column a --srs --to-hz 600", "--to-hz"},
           {trace() + " --column a --srs --to-hz 500", "--to-hz"},
           {trace() + " --column a --psd --grms-to-hz 700", "--grms-to-hz"},
           {trace() + " --column a --fds --b 0", "--b"},
           {trace() + " --column a --fds --b -2", "--b"},
           {trace() + " --column a --fds --b 40", "--b"},
           {trace() + " --column a --srs --q 0.2", "--q"},
           {trace() + " --column a --profile astm-nope", "--profile"},
           {trace() + " --column a --rms-window-s 0", "--rms-window-s"},
           {trace() + " --column a --psd --srs", "--out"},
           // an option given makes its failure an error even without a CSV asked for
           {short_trace + " --column a --segment 1000", "--segment"},
           {trace() + " --column a --segment 1009", "--segment"},  // a prime: no FFT length
           {trace() + " --column a --from-hz 150", "--from-hz"},
           {trace() + " --column a --profile /nonexistent/p.toml", "--profile"}}) {
    const Result r = run("analyze " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  // the list of profiles comes with an unknown one
  EXPECT_NE(run("analyze " + trace() + " --column a --profile x").err.find("astm-d4169-truck-al2"),
            std::string::npos);
  // half a second: the default 1 s moving-RMS window shrinks to the record, with a note
  const Result half =
      run("analyze " + write_temp("ridelab_cargo_half.csv", trace_csv(500)) + " --column a --psd");
  EXPECT_EQ(half.code, 0) << half.err;
  EXPECT_NE(half.err.find("rms_window_s"), std::string::npos) << half.err;
  // a profile file of one's own
  const std::string mine =
      write_temp("my-profile.toml",
                 "name = \"my-profile\"\ntitle = \"mine\"\nsource = \"a test\"\nstated_grms_g = 0\n"
                 "test_duration_s = 0\nfrequency_hz = [2, 100]\npsd_g2_per_hz = [0.001, 0.001]\n");
  const Result own = run("analyze " + trace() + " --column a --profile " + mine);
  ASSERT_EQ(own.code, 0) << own.err;
  EXPECT_EQ(nlohmann::json::parse(own.out)["cargo_protection"]["profiles"][0]["name"],
            "my-profile");
  // a short trace without --psd still gets its comfort metrics, and says why the rest is missing
  const Result plain = run("analyze " + short_trace + " --column a");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_NE(plain.out.find("cargo_protection_note"), std::string::npos);
}

std::string scenario_with(const std::string& metrics) {
  std::string s =
      "name = \"cargo-keys\"\n[simulation]\nduration_s = 2.0\n[road]\nkind = \"bump\"\n"
      "[metrics]\n" +
      metrics + "\n[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n";
  return write_temp("ridelab_cargo_keys.toml", s);
}

TEST(CargoCli, ScenarioKeysAreReadAndCheckedAtTheirLine) {
  for (const auto& [metrics, want] : std::vector<std::pair<std::string, std::string>>{
           {"profiles = [\"astm-nope\"]", ":7: metrics.profiles: unknown profile"},
           {"fatigue_b = 0", ":7: metrics.fatigue_b"},
           {"srs_q = 0.1", ":7: metrics.srs_q"},
           {"srs_band_hz = [1, 600]", ":7: metrics.srs_band_hz"},
           {"fds_band_hz = [1, 2, 3]", ":7: metrics.fds_band_hz"},
           {"psd_segment = 1.5", ":7: metrics.psd_segment"},
           {"rms_window_s = 5", ":7: metrics.rms_window_s"},
           {"critical_delta_v_m_s = 1", "metrics.critical_acceleration_g"},
           {"profiles = [\"missing.toml\"]", "missing.toml"},
           {"srs_qq = 3", ":7: metrics.srs_qq: unknown key"}}) {
    const Result r = run("simulate " + scenario_with(metrics) + " --no-figures --out /tmp/x-never");
    EXPECT_EQ(r.code, 2) << metrics << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << metrics << ": " << r.err;
    EXPECT_FALSE(fs::exists("/tmp/x-never"));
  }
}

TEST(CargoCli, SimulateTheTruckShowsTheBlockTheJsonTheCsvsAndTheFigures) {
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_cargo_truck_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Result r = run("simulate data/vehicles/truck-iso-c-80kmh-laden.toml --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("For the packaging engineer"), std::string::npos);
  EXPECT_NE(r.out.find("passive floor: Grms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("astm-d4169-truck-al2: Grms x"), std::string::npos);
  const auto j = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  for (const char* sys : {"passive", "fuzzy"}) {
    const auto& c = j["systems"][sys]["cargo_protection"]["floor"];
    EXPECT_GT(c["psd"]["grms_g"].get<double>(), 0.01) << sys;
    EXPECT_EQ(c["column"], "floor_accel_m_s2");
    ASSERT_FALSE(c["profiles"].empty());
    // 80 km/h: the trip distance per test minute is the time times the speed
    for (const auto& p : c["profiles"])
      if (p["trip_s_per_test_minute"].is_number())
        EXPECT_NEAR(p["trip_m_per_test_minute"].get<double>(),
                    p["trip_s_per_test_minute"].get<double>() * 80 / 3.6, 1e-9);
    EXPECT_TRUE(fs::exists(dir / "cargo_protection" / (std::string(sys) + "_floor_psd.csv")));
    EXPECT_TRUE(fs::exists(dir / "cargo_protection" / (std::string(sys) + "_floor_fds.csv")));
  }
  const std::string html = [&] {
    std::stringstream s;
    s << std::ifstream(dir / "report.html").rdbuf();
    return s.str();
  }();
  EXPECT_NE(html.find("For the packaging engineer"), std::string::npos);
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* f : {"passive_psd", "passive_srs", "passive_fds", "passive_moving_rms"})
      EXPECT_TRUE(fs::exists(dir / "figures" / (std::string(f) + ".svg"))) << f;
  }
  fs::remove_all(dir);
}

}  // namespace
