#pragma once
// What the reader fuzz targets hold every input to, shared with the test that replays the
// inputs they found (tests/fuzz/reader_regressions_test.cpp). Each check returns "" or what
// went wrong; the reader's documented error is the only exception it catches, so any other one
// reaches the caller (libFuzzer reports it as a crash, the test as a failure).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/cargo_protection.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/metrics/psd_profile.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/csv_columns.hpp"
#include "ridelab/scenario/profile_file.hpp"
#include "ridelab/scenario/run.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::fuzz {

/// Road profile CSV (road::read_table_csv): road::TableError, or a table that validates, whose
/// first column is finite and strictly increasing and whose heights are finite; evaluate() is
/// finite everywhere and check_covers() throws nothing but std::invalid_argument.
inline std::string check_road_csv(std::string_view text) {
  std::istringstream in{std::string(text)};
  road::Table t;
  try {
    t = road::read_table_csv(in, "fuzz.csv", 10.0);
  } catch (const road::TableError&) {
    return "";
  }
  if (t.abscissa.size() < 2 || t.abscissa.size() != t.height_m.size()) return "sizes";
  for (std::size_t i = 0; i < t.abscissa.size(); ++i) {
    if (!std::isfinite(t.abscissa[i]) || !std::isfinite(t.height_m[i])) return "not finite";
    if (i && !(t.abscissa[i] > t.abscissa[i - 1])) return "not increasing";
  }
  const road::Profile p = t;
  road::validate(p);  // std::invalid_argument would be a bug: the reader's table is valid
  const double span = t.abscissa.back() - t.abscissa.front();
  for (double u : {-0.5, 0.0, 0.25, 0.5, 1.0, 1.5}) {
    const double s = t.abscissa.front() + u * span;
    const double time = t.spatial ? s / t.speed_m_per_s : s;
    const model::RoadInput r = road::evaluate(p, time);
    // a finite table can still have a slope beyond the double range (1e300 over 1e-300)
    if (!std::isfinite(r.height_m) || std::isnan(r.rate_m_per_s)) return "evaluate";
  }
  for (double d : {0.0, 1.0, t.abscissa.back(), 1e300}) {
    if (!(d >= 0)) continue;
    try {
      road::check_covers(p, d);
    } catch (const std::invalid_argument& e) {
      if (std::string_view(e.what()).substr(0, 11) != "road.file: ") return "check_covers";
    }
  }
  return "";
}

/// Trace CSV of `ridelab analyze` (scenario::read_columns): ScenarioError, or columns of equal
/// length, finite, with increasing line numbers; and the acceleration metrics of a column that
/// analyze would take (8 rows or more, within kMaxAcceleration_m_s2) are finite.
inline std::string check_trace_csv(std::string_view text) {
  std::istringstream in{std::string(text)};
  scenario::CsvColumns c;
  try {
    c = scenario::read_columns(in, "fuzz.csv", {"t_s", "body_accel_m_s2"});
  } catch (const scenario::ScenarioError&) {
    return "";
  }
  if (c.values.size() != 2) return "columns";
  // a velocity column, read as `ridelab analyze --velocity-column body_velocity_m_s` reads it
  std::vector<double> velocity;
  if (std::find(c.header.begin(), c.header.end(), "body_velocity_m_s") != c.header.end()) {
    std::istringstream again{std::string(text)};
    try {
      scenario::CsvColumns v = scenario::read_columns(
          again, "fuzz.csv", {"t_s", "body_accel_m_s2", "body_velocity_m_s"});
      if (v.values.size() != 3 || v.values[2].size() != c.lines.size()) return "velocity sizes";
      velocity = std::move(v.values[2]);
    } catch (const scenario::ScenarioError&) {
    }
  }
  for (const auto& col : c.values) {
    if (col.size() != c.lines.size()) return "sizes";
    for (double v : col)
      if (!std::isfinite(v)) return "not finite";
  }
  for (std::size_t i = 1; i < c.lines.size(); ++i)
    if (!(c.lines[i] > c.lines[i - 1])) return "lines";
  const auto& a = c.values[1];
  if (a.size() < 8) return "";
  for (double v : a)
    if (std::fabs(v) > metrics::kMaxAcceleration_m_s2) return "";
  const auto m = metrics::acceleration_metrics(a, 1000.0);
  for (double v :
       {m.peak, m.rms, m.crest_factor, m.aw, m.vdv, m.weighted_peak, m.weighted_crest_factor})
    if (!std::isfinite(v)) return "metrics";
  // with a velocity column: its period means, within the bound analyze checks them against
  for (double v : velocity)
    if (!std::isfinite(v)) return "velocity not finite";
  if (!velocity.empty()) {
    const std::vector<double> means = metrics::period_means(velocity, 1000.0);
    bool bounded = true;
    for (double v : means)
      bounded = bounded && std::fabs(v) <= metrics::kMaxAcceleration_m_s2;
    if (bounded) {
      const auto mm = metrics::acceleration_metrics(a, means, 1000.0);
      for (double v : {mm.peak, mm.rms, mm.crest_factor, mm.aw, mm.vdv, mm.weighted_peak,
                       mm.weighted_crest_factor})
        if (!std::isfinite(v)) return "metrics of the period means";
    }
  }
  // the packaging analyses `ridelab analyze` runs on what it read: a FieldError (a record too
  // short for a PSD segment or a moving-RMS window), or numbers that are not NaN where they
  // must be defined (a short grid keeps each input fast)
  metrics::CargoProtectionConfig cfg;
  cfg.rms_window_s = 0.01;
  cfg.srs_low_hz = cfg.fds_low_hz = 5;
  cfg.srs_high_hz = cfg.fds_high_hz = 80;
  cfg.srs_band_given = cfg.fds_band_given = true;
  try {
    const metrics::CargoProtection p = metrics::cargo_protection(
        a, 1000.0, cfg, scenario::builtin_profiles(), "floor", "body_accel_m_s2");
    for (double v : {p.grms_g, p.largest_shock.delta_v_m_s, p.stats_g.rms, p.stats_g.kurtosis,
                     p.stats_g.share_above_3rms})
      if (!std::isfinite(v)) return "cargo protection";
    for (double v : p.srs_g.srs)
      if (!std::isfinite(v)) return "srs";
    for (double v : p.fds.damage)
      if (!std::isfinite(v) || v < 0) return "fds";
    for (const auto& r : p.profiles)
      if (std::isnan(r.comparison.grms_ratio) || std::isnan(r.equivalence.test_time_s))
        return "profile comparison";
  } catch (const FieldError&) {
  }
  return "";
}

/// A private folder for the scenario reader's inputs, holding the .fis files and a road profile
/// that the seeds name (paper.fis, gain-schedule.fis, road.csv). Removed by the destructor.
class ScenarioFolder {
 public:
  explicit ScenarioFolder(const std::string& source_dir) {
    namespace fs = std::filesystem;
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir_ = base / ("ridelab-fuzz-scenario-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    for (const char* f : {"paper.fis", "gain-schedule.fis"})
      fs::copy_file(fs::path(source_dir) / "data" / f, dir_ / f,
                    fs::copy_options::overwrite_existing);
    std::ofstream(dir_ / "road.csv") << "x_m,height_m\n0,0\n1,0.05\n2,0\n50,0\n";
  }
  ScenarioFolder(const ScenarioFolder&) = delete;
  ScenarioFolder& operator=(const ScenarioFolder&) = delete;
  ~ScenarioFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string scenario_path() const { return (dir_ / "scenario.toml").string(); }

 private:
  std::filesystem::path dir_;
};

/// Scenario TOML (scenario::read_scenario): ScenarioError, or a scenario whose road, simulation
/// settings, actuator and controllers are valid and whose road is finite over the run.
inline std::string check_scenario(std::string_view text, const ScenarioFolder& folder) {
  const std::string path = folder.scenario_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) return "cannot write " + path;
  }
  scenario::Scenario s;
  try {
    s = scenario::read_scenario(path);
  } catch (const scenario::ScenarioError&) {
    return "";
  }
  road::validate(s.road);  // std::invalid_argument would be a bug: the reader validated these
  s.sim.validate();
  model::validate(s.vehicle);  // FieldError would be a bug: the reader validated the vehicle
  s.actuator.validate();       // FieldError would be a bug too: the reader validated the actuator
  const auto plant = model::make_plant(s.vehicle);
  if (plant->signals().empty() || plant->corners().size() != plant->actuators().size())
    return "plant";
  if (plant->contacts().size() > 1 && !(s.road_speed_m_per_s > 0)) return "no speed for axles";
  if (s.controllers.empty()) return "no controllers";
  for (const auto& c : s.controllers) {  // as a run builds them (an lqr needs the plant)
    const scenario::SystemRun run = scenario::prepare_run(s, c);
    if (run.controllers.size() != plant->actuators().size()) return "controller " + c.name;
    for (const auto& built : run.controllers)
      if (!built) return "controller " + c.name;
  }
  for (double u : {0.0, 0.3, 0.5, 1.0}) {
    const model::RoadInput r = road::evaluate(s.road, u * s.sim.duration_s);
    if (!std::isfinite(r.height_m) || std::isnan(r.rate_m_per_s)) return "road";
  }
  return "";
}

/// A private file for the profile reader's inputs (read_psd_profile takes a path), under
/// /dev/shm when there is one. Removed by the destructor.
class ProfileFile {
 public:
  ProfileFile() {
    namespace fs = std::filesystem;
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir_ = base / ("ridelab-fuzz-profile-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ProfileFile(const ProfileFile&) = delete;
  ProfileFile& operator=(const ProfileFile&) = delete;
  ~ProfileFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path() const { return (dir_ / "profile.toml").string(); }

 private:
  std::filesystem::path dir_;
};

/// Shaker test profile TOML (scenario::read_psd_profile): ScenarioError, or a profile that
/// validates, whose psd_at() gives its breakpoints back and is finite between them, whose
/// grms() is finite and positive; and compare_to_profile() of a flat spectrum reaching past
/// its last breakpoint gives an ordered band and bands inside it, and no NaN.
inline std::string check_profile(std::string_view text, const ProfileFile& file) {
  {
    std::ofstream out(file.path(), std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) return "cannot write " + file.path();
  }
  metrics::PsdProfile p;
  try {
    p = scenario::read_psd_profile(file.path());
  } catch (const scenario::ScenarioError&) {
    return "";
  }
  p.validate();  // FieldError would be a bug: the reader validated the profile
  const auto& f = p.frequency_hz;
  if (f.size() < 2 || f.size() != p.psd_g2_per_hz.size()) return "sizes";
  const double g = p.grms();
  if (!std::isfinite(g) || !(g > 0)) return "grms";
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (p.psd_at(f[i]) != p.psd_g2_per_hz[i]) return "psd_at at a breakpoint";
    if (i + 1 < f.size()) {
      const double mid = std::clamp(std::sqrt(f[i]) * std::sqrt(f[i + 1]), f[i], f[i + 1]);
      if (!std::isfinite(p.psd_at(mid)) || p.psd_at(mid) < 0) return "psd_at between";
      if (!std::isfinite(p.grms(f[i], mid))) return "grms of a band";
    }
  }
  const double top = 1.5 * f.back();
  if (!std::isfinite(top)) return "";
  metrics::Spectrum s;
  s.df = f.back() / 32;
  for (int k = 0; k <= 48; ++k) {
    s.f.push_back(k * s.df);
    s.psd.push_back(1e-3);
  }
  const metrics::ProfileComparison c = metrics::compare_to_profile(s, p);
  if (!(c.band_low_hz < c.band_high_hz)) return "comparison band";
  if (!std::isfinite(c.run_grms_g) || !std::isfinite(c.profile_grms_g) ||
      std::isnan(c.grms_ratio) || std::isnan(c.exceedance_max_ratio))
    return "comparison figures";
  double last = c.band_low_hz;
  for (const auto& [lo, hi] : c.exceedance_bands_hz) {
    if (!(lo >= last && lo < hi && hi <= c.band_high_hz)) return "exceedance bands";
    last = hi;
  }
  return "";
}

}  // namespace ridelab::fuzz
