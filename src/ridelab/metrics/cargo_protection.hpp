#pragma once
// What a packaging engineer asks of an acceleration record (the load floor's, the cargo's, or a
// measured accelerometer log): its PSD in g^2/Hz against the truck test profiles, the shock
// response spectrum and the largest shock's velocity change against a damage boundary, the
// fatigue damage spectrum and the shaker time that does the same damage, and how far the record
// is from the stationary Gaussian process a shaker plays. docs/cargo.md explains each analysis,
// its standard and its parameters.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/fatigue.hpp"
#include "ridelab/metrics/nongaussian.hpp"
#include "ridelab/metrics/psd_profile.hpp"
#include "ridelab/metrics/spectrum.hpp"
#include "ridelab/metrics/srs.hpp"

namespace ridelab::metrics {

/// The analyses' parameters ([metrics] in a scenario; the options of `ridelab analyze`).
struct CargoProtectionConfig {
  double grms_low_hz = 1, grms_high_hz = 200;  ///< the Grms band (clipped to Nyquist)
  std::size_t psd_segment = 0;  ///< samples per Welch segment; 0: default_psd_segment
  double srs_q = 10;
  double srs_low_hz = 1, srs_high_hz = 500;  ///< the SRS grid (12 per octave)
  double fatigue_b = 5;                      ///< Basquin exponent of the FDS
  double fds_q = 10;
  double fds_low_hz = 1, fds_high_hz = 200;  ///< the FDS grid (12 per octave)
  /// How the FDS oscillators meet the record's start (fatigue.hpp): a record is taken as a
  /// window of a longer motion (a logger's) unless it starts from rest (a run from rest).
  FdsStart fds_start = FdsStart::settled;
  /// true: the band was given: reaching Nyquist is an error, beyond fs / 10 a note; false: a
  /// default band, clipped to fs / 10 (10 samples a cycle: peaks read at most 5% low).
  bool srs_band_given = false, fds_band_given = false;
  double rms_window_s = 1;  ///< the moving RMS window
  /// false: a default window, shortened to a record shorter than it (with a note)
  bool rms_window_given = false;
  /// ASTM D3332's damage boundary of the product: critical velocity change and critical
  /// acceleration; 0: not given (the shock is reported, not judged).
  double critical_delta_v_m_s = 0, critical_acceleration_g = 0;
  /// Throws FieldError with the scenario key: srs_q, srs_band_hz, fatigue_b, fds_q, fds_band_hz,
  /// rms_window_s, psd_segment (at least 16 samples, no prime factor above 7: the FFT's length),
  /// critical_delta_v_m_s, critical_acceleration_g.
  void validate() const;
};

/// One truck profile against the record.
struct ProfileResult {
  ProfileComparison comparison;        ///< Grms ratio and exceedance bands (psd_profile.hpp)
  TestTimeEquivalence equivalence;     ///< shaker time doing the record's fatigue damage
  double profile_test_duration_s = 0;  ///< the standard's own time at this profile (0: none)
};

/// The largest shock against the damage boundary (ASTM D3332: damage needs both the critical
/// velocity change and the critical acceleration exceeded).
struct ShockJudgement {
  bool given = false;
  bool exceeded = false;
  double delta_v_ratio = 0, acceleration_ratio = 0;  ///< shock / critical
};

struct CargoProtection {
  std::string signal;  ///< "floor", "cargo", or the analysed column
  std::string column;  ///< the trace column
  double sample_rate_hz = 0, duration_s = 0;
  // PSD
  std::size_t psd_segment = 0;
  Spectrum psd_g2_per_hz;
  double grms_low_hz = 0, grms_high_hz = 0, grms_g = 0;  ///< from the PSD over the band
  std::vector<ProfileResult> profiles;
  // shocks
  ShockResponseSpectrum srs_g;  ///< maximax absolute-acceleration SRS [g] of the whole record
  ShockEvent largest_shock;
  /// The SRS of the largest shock alone: the record from 1 s before its pulse to 1 s after
  /// (the residual response follows in closed form), on the same grid.
  ShockResponseSpectrum event_srs_g;
  ShockJudgement damage_boundary;
  // fatigue
  FatigueDamageSpectrum fds;             ///< rainflow on each SDOF response (g^b)
  FatigueDamageSpectrum fds_dirlik;      ///< the spectral check, from the PSD
  double dirlik_to_rainflow_median = 0;  ///< median over f of fds_dirlik / fds
  // non-Gaussian statistics (in g)
  NonGaussianStats stats_g;
  std::vector<std::string> notes;  ///< caveats of this analysis (a band beyond fs / 10, ...)
};

/// Every analysis of one acceleration record [m/s^2] sampled at fs_hz, against `profiles`.
/// Throws FieldError (the config's keys; "psd_segment" for a record shorter than one segment)
/// or std::invalid_argument.
CargoProtection cargo_protection(std::span<const double> accel_m_s2, double fs_hz,
                                 const CargoProtectionConfig& config,
                                 const std::vector<PsdProfile>& profiles, std::string signal,
                                 std::string column);

/// The checks of an acceleration record before its analyses, shared by `ridelab analyze` and
/// Python's analyze (each names the record's parts its own way: `name`, the field). The record
/// holds at least 8 samples (`count` of them, counted as `unit`: "rows", "samples"). Throws
/// FieldError(name, "N UNIT; at least 8 are needed").
void check_record_length(std::size_t count, const std::string& name, const std::string& unit);

/// A sample of the record refused by check_record_values: its index in the record.
class SampleError : public FieldError {
 public:
  SampleError(std::string field, std::string message, std::size_t index)
      : FieldError(std::move(field), std::move(message)), index_(index) {}
  std::size_t index() const noexcept { return index_; }

 private:
  std::size_t index_;
};
/// Every sample finite and within +-kMaxAcceleration_m_s2 (iso2631.hpp). Throws SampleError
/// naming `name` and the first sample beyond.
void check_record_values(std::span<const double> accel_m_s2, const std::string& name);

/// The record's step `dt_s` positive and its sample rate within the Wk weighting's
/// (kWkMinSampleRate_hz, kWkMaxSampleRate_hz]. Throws FieldError naming `name`.
void check_record_step(double dt_s, const std::string& name);

/// A profile's own fatigue damage per second at the grid of `trip` (fds_dirlik of its PSD sampled
/// on a 0.005 Hz grid; a shaker plays a stationary Gaussian record), for equivalent_test_time().
/// Remembered for the process (thread-safe; by the profile's breakpoints, the grid, Q and b, at
/// most 64 of them): a study's systems, a sweep's cases and a tuner's evaluations ask for the
/// same few, and each takes tens of milliseconds.
FatigueDamageSpectrum profile_damage_per_second(const PsdProfile& profile,
                                                const FatigueDamageSpectrum& trip);

}  // namespace ridelab::metrics
