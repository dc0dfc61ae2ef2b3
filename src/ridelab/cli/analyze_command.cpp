// `ridelab analyze TRACE.csv`: the comfort metrics of an acceleration column and what a packaging
// engineer asks of it (metrics/cargo_protection.hpp): the PSD against the truck profiles, the
// shock response spectrum, the fatigue damage spectrum and the equivalent shaker time, and the
// non-Gaussian statistics. JSON on stdout; one CSV on stdout with --psd, --srs or --fds; every
// file (and the figures) into a new folder with --out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "ridelab/cli/commands.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/metrics/cargo_protection.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/report/cargo_protection.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/report/terminal.hpp"
#include "ridelab/scenario/csv_columns.hpp"
#include "ridelab/scenario/profile_file.hpp"

namespace ridelab::cli {
namespace {

struct AnalyzeArgs {
  std::string trace, column = "body_accel_m_s2", out;
  std::optional<std::string> velocity_column;
  bool psd = false, srs = false, fds = false, force = false, from_rest = false;
  std::vector<std::string> profiles;
  metrics::CargoProtectionConfig config;
  std::optional<double> from_hz, to_hz, q, grms_from_hz, grms_to_hz;
};

// The option a FieldError of CargoProtectionConfig is about.
std::string option_of(const std::string& field) {
  if (field == "psd_segment") return "--segment";
  if (field == "srs_q" || field == "fds_q") return "--q";
  if (field == "srs_band_hz" || field == "fds_band_hz") return "--from-hz/--to-hz";
  if (field == "fatigue_b") return "--b";
  if (field == "grms_band_hz") return "--grms-from-hz/--grms-to-hz";
  std::string o = "--" + field;
  for (char& c : o)
    if (c == '_') c = '-';
  return o;
}

int bad(const std::string& msg) {
  std::cerr << "ridelab: error: " << msg << "\n";
  return kExitBadInput;
}

int analyze(AnalyzeArgs& a) {
  const int csvs = int(a.psd) + int(a.srs) + int(a.fds);
  if (csvs > 1 && a.out.empty())
    return bad(
        "--psd, --srs and --fds each write their CSV on stdout: give one of them, or "
        "--out DIR for every file");
  // the options: checked before the trace is read
  metrics::CargoProtectionConfig& cfg = a.config;
  if (a.q) cfg.srs_q = cfg.fds_q = *a.q;
  if (a.from_rest) cfg.fds_start = metrics::FdsStart::rest;
  if (a.from_hz) {
    if (!(*a.from_hz > 0 && std::isfinite(*a.from_hz)))
      return bad("--from-hz: must be a positive frequency, got " + shown_number(*a.from_hz));
    cfg.srs_low_hz = cfg.fds_low_hz = *a.from_hz;
  }
  if (a.to_hz) {  // given: reaching Nyquist is an error (a default is clipped to fs / 10)
    if (!(*a.to_hz > cfg.srs_low_hz && std::isfinite(*a.to_hz)))
      return bad("--to-hz: must be above --from-hz (" + shown_number(cfg.srs_low_hz) +
                 " Hz), got " + shown_number(*a.to_hz));
    cfg.srs_high_hz = cfg.fds_high_hz = *a.to_hz;
    cfg.srs_band_given = cfg.fds_band_given = true;
  }
  if (a.grms_from_hz) cfg.grms_low_hz = *a.grms_from_hz;
  if (a.grms_to_hz) cfg.grms_high_hz = *a.grms_to_hz;
  try {
    cfg.validate();
  } catch (const FieldError& e) {
    return bad(option_of(e.field()) + ": " + e.message());
  }
  std::vector<metrics::PsdProfile> profiles;
  try {
    if (a.profiles.empty())
      profiles = scenario::builtin_profiles();
    else
      for (const auto& name : a.profiles)
        profiles.push_back(scenario::find_profile_or_file(name));
  } catch (const std::invalid_argument& e) {
    return bad(std::string("--profile: ") + e.what());
  } catch (const scenario::ScenarioError& e) {
    return bad(std::string("--profile: ") + e.what());
  }
  // an analysis option the user gave makes its failure an error, not a note
  const metrics::CargoProtectionConfig defaults;
  const bool asked = csvs > 0 || !a.out.empty() || !a.profiles.empty() || a.from_hz || a.to_hz ||
                     a.q || a.grms_from_hz || a.grms_to_hz || cfg.psd_segment != 0 ||
                     cfg.fatigue_b != defaults.fatigue_b ||
                     cfg.rms_window_s != defaults.rms_window_s || cfg.critical_delta_v_m_s != 0 ||
                     cfg.critical_acceleration_g != 0;
  cfg.rms_window_given = cfg.rms_window_s != defaults.rms_window_s;
  std::unique_ptr<report::OutputFolder> folder;
  if (!a.out.empty()) {
    // every file it reads: the trace and each --profile given as a file
    std::vector<std::string> inputs = {a.trace};
    for (const auto& p : a.profiles) {
      std::error_code ec;
      if (std::filesystem::exists(std::filesystem::symlink_status(p, ec))) inputs.push_back(p);
    }
    folder = std::make_unique<report::OutputFolder>(a.out, inputs, a.force, "analyze", as_option);
  }

  // the velocity the acceleration is the rate of, when asked for (never guessed: a logger's
  // velocity channel may be held, filtered or unused); the note below says when a ridelab trace
  // has one (X_velocity_m_s beside X_accel_m_s2)
  std::vector<std::string> required = {"t_s", a.column};
  std::string velocity_name = a.velocity_column.value_or("");
  if (velocity_name == "none") velocity_name.clear();  // the default, said explicitly
  if (!velocity_name.empty()) {
    if (velocity_name == a.column || velocity_name == "t_s")
      return bad("--velocity-column: " + velocity_name + " is " +
                 (velocity_name == "t_s" ? "the time" : "the acceleration (--column) itself") +
                 "; name the velocity [m/s] whose rate the acceleration is");
    required.push_back(velocity_name);
  }
  const std::string accel_suffix = "accel_m_s2";
  std::string twin;  // a ridelab trace's velocity beside its acceleration
  if (velocity_name.empty() && a.column.size() > accel_suffix.size() &&
      a.column.compare(a.column.size() - accel_suffix.size(), accel_suffix.size(), accel_suffix) ==
          0) {
    twin = a.column.substr(0, a.column.size() - accel_suffix.size()) + "velocity_m_s";
  }
  const auto csv = scenario::read_columns(a.trace, required);
  const auto& t = csv.values[0];
  const auto& acc = csv.values[1];
  const std::vector<double>& velocity = csv.values.size() > 2 ? csv.values[2] : acc;
  // only its name in the header: its values are not read
  const bool twin_present =
      !twin.empty() && std::find(csv.header.begin(), csv.header.end(), twin) != csv.header.end();
  const auto fail = [&](std::size_t line, const std::string& msg) {
    return bad(a.trace + ":" + (line ? std::to_string(line) + ":" : "") + " " + msg);
  };
  try {
    metrics::check_record_length(t.size(), a.trace, "rows");
    metrics::check_record_values(acc, a.column);
  } catch (const metrics::SampleError& e) {
    return fail(csv.lines[e.index()], e.what());
  } catch (const FieldError& e) {
    return fail(0, e.message());
  }
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double d = t[i] - t[i - 1];
    if (!(d > 0) || !std::isfinite(dt) || std::fabs(d - dt) > 0.01 * dt)
      return fail(csv.lines[i], "t_s must increase in equal steps (within 1%); from line " +
                                    std::to_string(csv.lines[i - 1]) + " it steps by " +
                                    shown_number(d) + " s against " + shown_number(dt) +
                                    " s on average: resample the log first");
  }
  try {
    metrics::check_record_step(dt, "t_s");
  } catch (const FieldError& e) {
    return fail(0, e.what());
  }
  const double fs = 1.0 / dt;
  // bands beyond what the record holds, named by the option that gave them
  if (a.to_hz && *a.to_hz >= fs / 2)
    return bad("--to-hz: " + shown_number(*a.to_hz) +
               " Hz is at or beyond the Nyquist frequency of " + a.trace + " (" +
               shown_number(fs / 2) + " Hz at " + shown_number(fs) + " Hz sampling)");
  if (a.grms_to_hz && *a.grms_to_hz > fs / 2)
    return bad("--grms-to-hz: " + shown_number(*a.grms_to_hz) +
               " Hz is beyond the Nyquist frequency of " + a.trace + " (" + shown_number(fs / 2) +
               " Hz at " + shown_number(fs) + " Hz sampling)");
  // a given profile must overlap the record's band, as simulate checks metrics.profiles
  for (std::size_t i = 0; i < a.profiles.size() && i < profiles.size(); ++i)
    if (profiles[i].frequency_hz.front() >= fs / 2)
      return bad("--profile " + a.profiles[i] + ": " + profiles[i].name + " starts at " +
                 shown_number(profiles[i].frequency_hz.front()) +
                 " Hz, at or beyond the Nyquist frequency of " + a.trace + " (" +
                 shown_number(fs / 2) + " Hz at " + shown_number(fs) +
                 " Hz sampling): nothing to compare; choose a profile within the record's band");
  // as simulate reads its own accelerations (metrics/ride.hpp): the peak from the samples,
  // the rest from each period's mean, the velocity's change over it
  std::vector<double> means;
  if (!velocity_name.empty()) {
    means = metrics::period_means(velocity, fs);
    // the velocity's change over a period is an acceleration too: within the same bound
    try {
      metrics::check_record_values(means, velocity_name);
    } catch (const metrics::SampleError& e) {
      return fail(csv.lines[e.index() + 1], velocity_name + ": its change from line " +
                                                std::to_string(csv.lines[e.index()]) +
                                                ", a mean acceleration: " + e.message());
    }
  }
  const auto m = velocity_name.empty() ? metrics::acceleration_metrics(acc, fs)
                                       : metrics::acceleration_metrics(acc, means, fs);
  nlohmann::ordered_json j;
  j["file"] = a.trace;
  j["column"] = a.column;
  if (velocity_name.empty())
    j["velocity_column"] = nullptr;
  else
    j["velocity_column"] = velocity_name;
  if (twin_present)
    j["velocity_note"] = "the trace has " + twin + ": with --velocity-column " + twin +
                         " the RMS, a_w and VDV come from each period's mean acceleration, as "
                         "ridelab simulate computes them for its own traces; here they come "
                         "from the samples";
  j["samples"] = acc.size();
  j["sample_rate_hz"] = fs;
  j["duration_s"] = t.back() - t.front();
  report::add_acceleration_metrics(j, m);

  std::optional<metrics::CargoProtection> cp;
  try {
    cp = metrics::cargo_protection(acc, fs, cfg, profiles, a.column, a.column);
  } catch (const FieldError& e) {
    // asked for: an error; else the comfort metrics stand and the JSON says why the rest is missing
    if (asked) return fail(0, option_of(e.field()) + ": " + e.message());
    j["cargo_protection_note"] = "not computed: " + option_of(e.field()) + ": " + e.message();
  }
  if (cp) j["cargo_protection"] = report::cargo_protection_json(*cp);
  throw_if_interrupted();
  const std::string summary =
      j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (!folder) {
    if (a.psd)
      std::cout << report::psd_csv(*cp);
    else if (a.srs)
      std::cout << report::srs_csv(*cp);
    else if (a.fds)
      std::cout << report::fds_csv(*cp);
    else {
      std::cout << summary;
      return kExitOk;
    }
    std::cerr << report::wrap_lines(report::cargo_protection_text(a.column, *cp));
    return kExitOk;
  }
  const std::filesystem::path dir = folder->path();
  report::write_file(dir / "summary.json", summary);
  report::write_file(dir / "psd.csv", report::psd_csv(*cp));
  report::write_file(dir / "srs.csv", report::srs_csv(*cp));
  report::write_file(dir / "fds.csv", report::fds_csv(*cp));
  report::write_file(dir / "moving_rms.csv", report::moving_rms_csv(*cp));
  const std::string missing = report::missing_figures_line(report::cargo_protection_figures(
      {&*cp}, profiles, dir / "figures", "trace", a.column + " of " + a.trace));
  throw_if_interrupted();
  const std::string warning = folder->commit();
  std::cout << report::wrap_lines(report::cargo_protection_text(a.column, *cp)) << "wrote " << a.out
            << "/ (summary.json, psd.csv, srs.csv, fds.csv, moving_rms.csv, figures/)\n";
  if (!missing.empty()) std::cerr << "ridelab: " << missing << "\n";
  if (!warning.empty()) std::cerr << "ridelab: warning: " << warning << "\n";
  return kExitOk;
}

}  // namespace

void add_analyze_command(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<AnalyzeArgs>();
  auto& cfg = a->config;
  CLI::App* an = app.add_subcommand(
      "analyze",
      "Acceleration metrics of a recorded trace (a t_s column and an acceleration column "
      "[m/s^2]) as JSON: ISO 2631-1 a_w, VDV, RMS, peak, crest factor, comfort, and the "
      "packaging analyses (PSD in g^2/Hz against the truck test profiles, shock response "
      "spectrum and the largest shock's delta V, fatigue damage spectrum and equivalent shaker "
      "time, kurtosis and moving RMS; docs/cargo.md)");
  an->add_option("trace", a->trace, "CSV file with a header row")->required();
  an->add_option("--column", a->column, "The acceleration column [m/s^2]")->capture_default_str();
  an->add_option("--velocity-column", a->velocity_column,
                 "The velocity column [m/s] the acceleration is the rate of: RMS, a_w and VDV "
                 "from each sample period's mean acceleration, as simulate computes them "
                 "(default: none, from the samples; on a ridelab trace, X_velocity_m_s beside "
                 "X_accel_m_s2)");
  an->add_flag("--psd", a->psd, "Write the PSD as CSV frequency_hz,psd_g2_per_hz on stdout");
  an->add_flag("--srs", a->srs, "Write the shock response spectrum as CSV frequency_hz,srs_g");
  an->add_flag("--fds", a->fds,
               "Write the fatigue damage spectrum as CSV frequency_hz,damage,damage_dirlik");
  an->add_option("--out", a->out,
                 "Write summary.json, psd.csv, srs.csv, fds.csv, moving_rms.csv and figures/ "
                 "into this new folder (an existing one only if ridelab wrote it)");
  add_force_flag(an, a->force);
  an->add_option("--profile", a->profiles,
                 "A truck test profile to compare with, by name or a .toml profile file "
                 "(repeatable; default: every profile of data/profiles)");
  an->add_option("--segment", cfg.psd_segment,
                 "Samples per Welch segment (default: the longest power of two of at most 4 s "
                 "and an eighth of the record)");
  an->add_option("--grms-from-hz", a->grms_from_hz, "Grms band, low end [Hz] (default 1)");
  an->add_option("--grms-to-hz", a->grms_to_hz,
                 "Grms band, high end [Hz] (default 200, clipped to Nyquist; given, it must stay "
                 "at or below Nyquist)");
  an->add_option("--q", a->q, "Quality factor of the SRS and FDS oscillators (default 10)");
  an->add_option("--from-hz", a->from_hz, "Lowest SRS and FDS frequency [Hz] (default 1)");
  an->add_flag("--from-rest", a->from_rest,
               "The record starts from rest (nothing moved before it: a simulation from rest, a "
               "shock test): the FDS counts every cycle from the first sample. Without it the "
               "record is a window of a longer motion, and each FDS oscillator's first three "
               "time constants Q / (pi f) are left to settle, not counted (docs/cargo.md)");
  an->add_option("--to-hz", a->to_hz,
                 "Highest SRS and FDS frequency [Hz] (default 500 for the SRS, 200 for the FDS, "
                 "each clipped to a tenth of the sample rate; given, it must stay below Nyquist)");
  an->add_option("--b", cfg.fatigue_b, "Basquin fatigue exponent of the FDS")
      ->capture_default_str();
  an->add_option("--rms-window-s", cfg.rms_window_s, "Moving RMS window [s]")
      ->capture_default_str();
  an->add_option("--critical-delta-v-m-s", cfg.critical_delta_v_m_s,
                 "The product's critical velocity change (ASTM D3332) [m/s]");
  an->add_option("--critical-acceleration-g", cfg.critical_acceleration_g,
                 "The product's critical acceleration (ASTM D3332) [g]");
  an->callback([&run, a] { run = [a] { return analyze(*a); }; });
}

}  // namespace ridelab::cli
