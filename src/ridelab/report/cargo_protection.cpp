#include "ridelab/report/cargo_protection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ridelab/metrics/peaks.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/gnuplot.hpp"
#include "ridelab/report/output_folder.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;
namespace {

using metrics::CargoProtection;

// The largest value of ys and its x (NaN, NaN for none).
std::pair<double, double> peak_of(const std::vector<double>& xs, const std::vector<double>& ys) {
  std::pair<double, double> best{std::nan(""), std::nan("")};
  for (std::size_t k = 0; k < ys.size() && k < xs.size(); ++k)
    if (std::isfinite(ys[k]) && !(ys[k] <= best.second)) best = {xs[k], ys[k]};
  return best;
}

std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string minutes(double s) {
  if (!std::isfinite(s)) return "-";
  char b[40];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.3g s", s);
  else if (s < 3600 * 10)
    std::snprintf(b, sizeof b, "%.3g min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.3g h", s / 3600);
  return b;
}

}  // namespace

void add_acceleration_metrics(nlohmann::ordered_json& j, const metrics::AccelerationMetrics& m) {
  j["iso2631_aw_m_s2"] = m.aw;
  j["vdv_m_s1_75"] = m.vdv;
  j["rms_m_s2"] = m.rms;
  j["peak_m_s2"] = m.peak;
  j["crest_factor"] = m.crest_factor;
  j["weighted_peak_m_s2"] = m.weighted_peak;
  j["weighted_crest_factor"] = m.weighted_crest_factor;
  j["comfort"] = m.comfort;
  if (m.weighted_crest_factor > 9)
    j["note"] = "weighted crest factor above 9: ISO 2631-1 asks for the VDV, not a_w";
  if (!m.band_limited)
    j["band_limit_note"] = "sampled at or below 250 Hz: the Wk 100 Hz band limit is left out";
}

nlohmann::ordered_json cargo_protection_json(const CargoProtection& c) {
  nlohmann::ordered_json j;
  j["signal"] = c.signal;
  j["column"] = c.column;
  j["sample_rate_hz"] = c.sample_rate_hz;
  j["duration_s"] = c.duration_s;
  j["psd"] = {{"method", "Welch, Hann window, 50% overlap"},
              {"segment_samples", c.psd_segment},
              {"resolution_hz", c.psd_g2_per_hz.df},
              {"grms_band_hz", {c.grms_low_hz, c.grms_high_hz}},
              {"grms_g", c.grms_g}};
  j["profiles"] = nlohmann::ordered_json::array();
  for (const auto& p : c.profiles) {
    const auto& k = p.comparison;
    nlohmann::ordered_json bands = nlohmann::ordered_json::array();
    for (const auto& [lo, hi] : k.exceedance_bands_hz)
      bands.push_back({lo, hi});
    j["profiles"].push_back(
        {{"name", k.profile},
         {"band_hz", {k.band_low_hz, k.band_high_hz}},
         {"run_grms_g", k.run_grms_g},
         {"profile_grms_g", k.profile_grms_g},
         {"grms_ratio", k.grms_ratio},
         {"exceedance_bands_hz", bands},
         {"exceedance_max_ratio", k.exceedance_max_ratio},
         {"equivalent_test_time_s", p.equivalence.test_time_s},
         {"governing_frequency_hz", p.equivalence.governing_frequency_hz},
         {"equivalent_test_time_median_s", metrics::median(p.equivalence.ratio)},
         {"trip_s_per_test_minute", p.equivalence.trip_s_per_test_minute},
         {"standard_test_time_s", p.profile_test_duration_s}});
  }
  const auto [srs_f, srs_peak] = peak_of(c.srs_g.frequency_hz, c.srs_g.srs);
  const auto& s = c.largest_shock;
  nlohmann::ordered_json shock = {
      {"srs_q", c.srs_g.q},
      {"srs_band_hz",
       {c.srs_g.frequency_hz.empty() ? 0.0 : c.srs_g.frequency_hz.front(),
        c.srs_g.frequency_hz.empty() ? 0.0 : c.srs_g.frequency_hz.back()}},
      {"srs_peak_g", srs_peak},
      {"srs_peak_frequency_hz", srs_f},
      {"event_srs_peak_g", peak_of(c.event_srs_g.frequency_hz, c.event_srs_g.srs).second},
      {"event_srs_peak_frequency_hz", peak_of(c.event_srs_g.frequency_hz, c.event_srs_g.srs).first},
      {"largest",
       {{"t_peak_s", s.t_peak_s},
        {"peak_g", s.peak_m_s2 / metrics::kStandardGravity},
        {"t_begin_s", s.t_begin_s},
        {"duration_s", s.duration_s},
        {"delta_v_m_s", s.delta_v_m_s}}}};
  if (c.damage_boundary.given)
    shock["damage_boundary"] = {{"delta_v_ratio", c.damage_boundary.delta_v_ratio},
                                {"acceleration_ratio", c.damage_boundary.acceleration_ratio},
                                {"exceeded", c.damage_boundary.exceeded}};
  j["shock"] = shock;
  const auto [fds_f, fds_peak] = peak_of(c.fds.frequency_hz, c.fds.damage);
  j["fatigue"] = {{"b", c.fds.b},
                  {"q", c.fds.q},
                  {"start", metrics::to_string(c.fds.start)},
                  {"band_hz",
                   {c.fds.frequency_hz.empty() ? 0.0 : c.fds.frequency_hz.front(),
                    c.fds.frequency_hz.empty() ? 0.0 : c.fds.frequency_hz.back()}},
                  {"damage_peak", fds_peak},
                  {"damage_peak_frequency_hz", fds_f},
                  {"dirlik_to_rainflow_median", c.dirlik_to_rainflow_median}};
  const auto& st = c.stats_g;
  j["statistics"] = {{"rms_g", st.rms},
                     {"skewness", st.skewness},
                     {"kurtosis", st.kurtosis},
                     {"share_above_2rms", st.share_above_2rms},
                     {"share_above_3rms", st.share_above_3rms},
                     {"moving_rms_window_s", st.window_s},
                     {"moving_rms_max_g", st.moving_rms_max},
                     {"moving_rms_p50_g", st.moving_rms_p50},
                     {"moving_rms_p90_g", st.moving_rms_p90}};
  if (!c.notes.empty()) j["notes"] = c.notes;
  return j;
}

std::string psd_csv(const CargoProtection& c) {
  std::string s = "frequency_hz,psd_g2_per_hz\n";
  const auto& p = c.psd_g2_per_hz;
  for (std::size_t k = 1; k < p.f.size(); ++k)
    s += csv_number(p.f[k]) + "," + csv_number(p.psd[k]) + "\n";
  return s;
}

std::string srs_csv(const CargoProtection& c) {
  std::string s = "frequency_hz,srs_g,event_srs_g\n";
  for (std::size_t k = 0; k < c.srs_g.frequency_hz.size(); ++k)
    s += csv_number(c.srs_g.frequency_hz[k]) + "," + csv_number(c.srs_g.srs[k]) + "," +
         csv_number(k < c.event_srs_g.srs.size() ? c.event_srs_g.srs[k] : std::nan("")) + "\n";
  return s;
}

std::string fds_csv(const CargoProtection& c) {
  std::string s = "frequency_hz,damage,damage_dirlik\n";
  for (std::size_t k = 0; k < c.fds.frequency_hz.size(); ++k)
    s += csv_number(c.fds.frequency_hz[k]) + "," + csv_number(c.fds.damage[k]) + "," +
         csv_number(k < c.fds_dirlik.damage.size() ? c.fds_dirlik.damage[k] : std::nan("")) + "\n";
  return s;
}

std::string moving_rms_csv(const CargoProtection& c) {
  std::string s = "window_start_s,moving_rms_g\n";
  for (std::size_t k = 0; k < c.stats_g.moving_rms.size(); ++k)
    s += csv_number(static_cast<double>(k) * c.stats_g.window_s) + "," +
         csv_number(c.stats_g.moving_rms[k]) + "\n";
  return s;
}

std::string cargo_protection_text(const std::string& who, const CargoProtection& c) {
  std::ostringstream o;
  const auto& s = c.largest_shock;
  const auto [srs_f, srs_peak] = peak_of(c.srs_g.frequency_hz, c.srs_g.srs);
  o << "  " << who << ": Grms " << g3(c.grms_g) << " g (" << g3(c.grms_low_hz) << "-"
    << g3(c.grms_high_hz) << " Hz), kurtosis " << g3(c.stats_g.kurtosis) << ", "
    << g3(100 * c.stats_g.share_above_3rms) << "% of the time beyond 3 RMS\n";
  o << "    largest shock " << g3(s.peak_m_s2 / metrics::kStandardGravity) << " g at "
    << g3(s.t_peak_s) << " s, delta V " << g3(s.delta_v_m_s) << " m/s; SRS (Q " << g3(c.srs_g.q)
    << ") peak " << g3(srs_peak) << " g at " << g3(srs_f) << " Hz";
  if (c.damage_boundary.given)
    o << (c.damage_boundary.exceeded ? "; BEYOND the damage boundary"
                                     : "; within the damage "
                                       "boundary");
  o << "\n";
  for (const auto& p : c.profiles) {
    const auto& k = p.comparison;
    o << "    " << k.profile << ": Grms x" << g3(k.grms_ratio) << " of the profile's";
    if (!k.exceedance_bands_hz.empty()) {
      o << ", above it in";
      std::size_t shown = 0;
      for (const auto& [lo, hi] : k.exceedance_bands_hz) {
        if (shown++ == 3) {
          o << " ...";
          break;
        }
        o << " " << g3(lo) << "-" << g3(hi) << " Hz";
      }
    }
    o << "; same damage (b " << g3(c.fds.b) << ") in " << minutes(p.equivalence.test_time_s)
      << " on the shaker (governed at " << g3(p.equivalence.governing_frequency_hz)
      << " Hz; median over the band " << minutes(metrics::median(p.equivalence.ratio)) << ")";
    if (p.profile_test_duration_s > 0)
      o << "; the standard's " << minutes(p.profile_test_duration_s);
    o << "\n";
  }
  for (const auto& n : c.notes)
    o << "    note: " << n << "\n";
  return o.str();
}

std::vector<Figure> cargo_protection_figures(const std::vector<const CargoProtection*>& cs,
                                             const std::vector<metrics::PsdProfile>& profiles,
                                             const fs::path& dir, const std::string& name,
                                             const std::string& who) {
  std::vector<Figure> out;
  if (cs.empty()) return out;
  fs::create_directories(dir);
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  const auto colour = [](std::size_t i) { return kColours[i % 5]; };
  const auto label = [&](const CargoProtection& c) { return c.signal + " (" + c.column + ")"; };

  {  // PSD with the profiles
    Figure f;
    f.name = name + "_psd";
    f.title = "Acceleration PSD against the truck test profiles: " + who;
    f.caption =
        "Welch PSD [g^2/Hz] (Hann, 50% overlap) of each signal; dashed: the test "
        "profiles' breakpoint tables (data/profiles)";
    std::ostringstream dat;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      dat << "# block " << i << ": " << label(*cs[i]) << " frequency_hz,psd_g2_per_hz\n";
      const auto& p = cs[i]->psd_g2_per_hz;
      for (std::size_t k = 1; k < p.f.size(); ++k)
        if (p.psd[k] > 0) dat << csv_number(p.f[k]) << "," << csv_number(p.psd[k]) << "\n";
      dat << "\n\n";
    }
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      dat << "# block " << cs.size() + i << ": " << profiles[i].name << "\n";
      for (std::size_t k = 0; k < profiles[i].frequency_hz.size(); ++k)
        dat << csv_number(profiles[i].frequency_hz[k]) << ","
            << csv_number(profiles[i].psd_g2_per_hz[k]) << "\n";
      dat << "\n\n";
    }
    write_file(dir / (f.name + ".dat"), dat.str());
    std::ostringstream gp;
    gp << "set title " << gnuplot::quote(f.title) << " noenhanced\n"
       << "set xlabel 'frequency [Hz]'\nset ylabel 'PSD [g^2/Hz]' noenhanced\n"
       << "set logscale xy\nset format y '10^{%L}'\nset grid xtics ytics mxtics mytics\n"
       << "set key outside right top noenhanced font ',9'\nset datafile separator ','\n"
       << "set xrange [0.5:" << csv_number(std::max(250.0, cs[0]->grms_high_hz)) << "]\n";
    // seven decades below the highest curve: a band-limited road's PSD falls to 1e-20 beyond
    // its cut-off, which would squeeze everything else into the top of the figure
    double top = 0;
    for (const auto* c : cs)
      for (std::size_t k = 1; k < c->psd_g2_per_hz.f.size(); ++k)
        if (c->psd_g2_per_hz.f[k] >= 0.5) top = std::max(top, c->psd_g2_per_hz.psd[k]);
    for (const auto& p : profiles)
      for (double v : p.psd_g2_per_hz)
        top = std::max(top, v);
    if (top > 0 && std::isfinite(top))
      gp << "set yrange [" << csv_number(top * 1e-7) << ":" << csv_number(top * 3) << "]\n";
    gp << "plot ";
    for (std::size_t i = 0; i < cs.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << i
         << " using 1:2 with lines lw 2 lc rgb '" << colour(i) << "' title "
         << gnuplot::quote(label(*cs[i]));
    for (std::size_t i = 0; i < profiles.size(); ++i)
      gp << ", \\\n     '" << f.name << ".dat' index " << cs.size() + i
         << " using 1:2 with lines dt 2 lw 1.5 lc rgb '#" << (i % 2 ? "777777" : "333333")
         << "' title " << gnuplot::quote(profiles[i].name);
    gp << "\n";
    out.push_back(gnuplot::run(dir, f, gnuplot::terminal_block(f.name, gp.str())));
  }
  {  // SRS
    Figure f;
    f.name = name + "_srs";
    f.title = "Shock response spectrum: " + who;
    f.caption = "maximax absolute-acceleration SRS [g], Q = " + g3(cs[0]->srs_g.q) +
                " (Smallwood's ramp-invariant filter): of the worst event (the largest shock, "
                "from 1 s before its pulse to 1 s after; solid) and of the whole record "
                "(every frequency's worst moment; dotted)";
    std::ostringstream dat;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      dat << "# block " << i << ": " << label(*cs[i]) << " frequency_hz,srs_g,event_srs_g\n";
      for (std::size_t k = 0; k < cs[i]->srs_g.frequency_hz.size(); ++k)
        dat << csv_number(cs[i]->srs_g.frequency_hz[k]) << "," << csv_number(cs[i]->srs_g.srs[k])
            << ","
            << csv_number(k < cs[i]->event_srs_g.srs.size() ? cs[i]->event_srs_g.srs[k]
                                                            : std::nan(""))
            << "\n";
      dat << "\n\n";
    }
    write_file(dir / (f.name + ".dat"), dat.str());
    std::ostringstream gp;
    gp << "set title " << gnuplot::quote(f.title) << " noenhanced\n"
       << "set xlabel 'natural frequency [Hz]'\nset ylabel 'peak acceleration [g]'\n"
       << "set logscale xy\nset grid xtics ytics mxtics mytics\n"
       << "set key top left noenhanced\nset datafile separator ','\nplot ";
    for (std::size_t i = 0; i < cs.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << i
         << " using 1:3 with lines lw 2 lc rgb '" << colour(i) << "' title "
         << gnuplot::quote(label(*cs[i]) + ", worst event") << ", \\\n     '" << f.name
         << ".dat' index " << i << " using 1:2 with lines dt 3 lw 1.5 lc rgb '" << colour(i)
         << "' title " << gnuplot::quote("whole record");
    gp << "\n";
    out.push_back(gnuplot::run(dir, f, gnuplot::terminal_block(f.name, gp.str())));
  }
  {  // FDS
    Figure f;
    f.name = name + "_fds";
    f.title = "Fatigue damage spectrum: " + who;
    std::string eq;
    for (const auto& p : cs[0]->profiles)
      eq += (eq.empty() ? "" : ", ") + p.comparison.profile + " " +
            minutes(p.equivalence.test_time_s);
    f.caption = "Miner damage of an SDOF (Q = " + g3(cs[0]->fds.q) +
                ", Basquin b = " + g3(cs[0]->fds.b) +
                ") over the record: rainflow (solid), Dirlik (dotted). " +
                "Shaker time doing the same damage (" + cs[0]->signal +
                "): " + (eq.empty() ? "no profile" : eq);
    std::ostringstream dat;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      dat << "# block " << i << ": " << label(*cs[i]) << " frequency_hz,damage,damage_dirlik\n";
      for (std::size_t k = 0; k < cs[i]->fds.frequency_hz.size(); ++k)
        if (cs[i]->fds.damage[k] > 0)
          dat << csv_number(cs[i]->fds.frequency_hz[k]) << "," << csv_number(cs[i]->fds.damage[k])
              << "," << csv_number(cs[i]->fds_dirlik.damage[k]) << "\n";
      dat << "\n\n";
    }
    write_file(dir / (f.name + ".dat"), dat.str());
    std::ostringstream gp;
    gp << "set title " << gnuplot::quote(f.title) << " noenhanced\n"
       << "set xlabel 'natural frequency [Hz]'\nset ylabel 'damage [g^b, Basquin constant 1]'\n"
       << "set logscale xy\nset format y '10^{%L}'\nset grid xtics ytics mxtics mytics\n"
       << "set key bottom left noenhanced\nset datafile separator ','\nplot ";
    for (std::size_t i = 0; i < cs.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << i
         << " using 1:2 with lines lw 2 lc rgb '" << colour(i) << "' title "
         << gnuplot::quote(label(*cs[i]) + " rainflow") << ", \\\n     '" << f.name
         << ".dat' index " << i << " using 1:3 with lines dt 3 lw 1.5 lc rgb '" << colour(i)
         << "' title " << gnuplot::quote("Dirlik");
    gp << "\n";
    out.push_back(gnuplot::run(dir, f, gnuplot::terminal_block(f.name, gp.str())));
  }
  {  // moving RMS histogram
    Figure f;
    f.name = name + "_moving_rms";
    f.title = "Distribution of the moving RMS: " + who;
    f.caption = "share of " + g3(cs[0]->stats_g.window_s) +
                " s windows per moving-RMS bin [g]; a stationary Gaussian record (a shaker's) "
                "would put nearly all in one bin";
    std::ostringstream dat;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const auto& st = cs[i]->stats_g;
      dat << "# block " << i << ": " << label(*cs[i]) << " bin_centre_g,share\n";
      for (std::size_t k = 0; k < st.histogram_shares.size(); ++k)
        dat << csv_number(0.5 * (st.histogram_edges[k] + st.histogram_edges[k + 1])) << ","
            << csv_number(st.histogram_shares[k]) << "\n";
      if (st.histogram_shares.empty()) dat << "nan,nan\n";
      dat << "\n\n";
    }
    write_file(dir / (f.name + ".dat"), dat.str());
    std::ostringstream gp;
    gp << "set title " << gnuplot::quote(f.title) << " noenhanced\n"
       << "set xlabel 'moving RMS [g]'\nset ylabel 'share of windows'\n"
       << "set grid ytics\nset style fill transparent solid 0.5 noborder\n"
       << "set key top right noenhanced\nset datafile separator ','\nplot ";
    for (std::size_t i = 0; i < cs.size(); ++i)
      gp << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << i
         << " using 1:2 with boxes lc rgb '" << colour(i) << "' title "
         << gnuplot::quote(label(*cs[i]));
    gp << "\n";
    out.push_back(gnuplot::run(dir, f, gnuplot::terminal_block(f.name, gp.str())));
  }
  return out;
}

}  // namespace ridelab::report
