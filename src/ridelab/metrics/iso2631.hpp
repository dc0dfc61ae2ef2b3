#pragma once
// Whole-body vibration after ISO 2631-1:1997: the Wk frequency weighting (vertical, seated),
// the weighted RMS a_w, the vibration dose value and the comfort labels of its Annex C.
#include <span>
#include <string>
#include <vector>

namespace ridelab::metrics {

/// The largest |acceleration| a recorded trace may hold: 1e6 m/s^2 (about 100 000 g, beyond any
/// vehicle or shock sensor). `ridelab analyze` rejects a sample beyond it with its line (a
/// corrupt log, or one not in m/s^2); acceleration_metrics() itself computes without overflow
/// up to the largest double.
inline constexpr double kMaxAcceleration_m_s2 = 1e6;
/// Wk as a digital filter needs its 12.5 Hz corner below the Nyquist frequency: fs > 25 Hz.
inline constexpr double kWkMinSampleRate_hz = 25;
/// ... and its 0.4 Hz high pass resolvable in double precision: fs <= 1 MHz.
inline constexpr double kWkMaxSampleRate_hz = 1e6;

/// |Wk(j 2 pi f)| of the standard's analogue filter: band limiting (high pass 0.4 Hz, low pass
/// 100 Hz, Butterworth), acceleration-velocity transition (12.5 Hz, Q 0.63) and upward step
/// (2.37 Hz, Q 0.91 / 3.35 Hz, Q 0.91): model::wk_sections(), the standard's sections.
double wk_gain(double f_hz) noexcept;

/// One second-order section, direct form II transposed.
struct Biquad {
  double b0, b1, b2, a1, a2;  // a0 = 1
  double z1 = 0, z2 = 0;
  double step(double x) noexcept {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
};

/// The Wk weighting as a digital filter for a signal sampled at fs: each of the standard's four
/// second-order sections by the bilinear transform, prewarped at its own corner frequency
/// (within 1.2% of the standard's table up to 80 Hz at 1 kHz). When fs / 2 is at or below
/// 125 Hz the 100 Hz band limit cannot be represented and is left out (the sampling itself
/// limits the band); `band_limited()` tells. Throws std::invalid_argument unless
/// kWkMinSampleRate_hz < fs <= kWkMaxSampleRate_hz.
class WkFilter {
 public:
  explicit WkFilter(double fs_hz);
  std::vector<double> apply(std::span<const double> a) const;
  bool band_limited() const noexcept { return band_limited_; }

 private:
  std::vector<Biquad> sections_;
  bool band_limited_ = true;
};

/// Acceleration metrics of one uniformly sampled signal [m/s^2].
struct AccelerationMetrics {
  double peak = 0;          ///< max |a|
  double rms = 0;           ///< unweighted
  double crest_factor = 0;  ///< peak / rms (of the unweighted signal)
  double aw = 0;            ///< ISO 2631-1 weighted RMS, Wk [m/s^2]
  double vdv = 0;           ///< vibration dose value (int a_w^4 dt)^(1/4) [m/s^1.75]
  double weighted_peak = 0;
  double weighted_crest_factor = 0;  ///< the standard's crest factor (> 9: use the VDV)
  std::string comfort;               ///< Annex C label for a_w
  bool band_limited = true;          ///< false when fs was too low for the 100 Hz limit
};
/// Throws std::invalid_argument when fewer than 2 samples or fs is not positive. Samples of any
/// finite size are fine (a signal beyond 2^200 or below 2^-200 is scaled by a power of two, so
/// that nothing overflows or underflows; in between, nothing is scaled). Outside the rates WkFilter
/// takes, aw, vdv and the weighted peak and crest factor are NaN and the comfort "unknown".
AccelerationMetrics acceleration_metrics(std::span<const double> a, double fs_hz);

/// The same for a signal that jumps at each sample (a body acceleration under a force held
/// between controller samples): the peak from the `samples`, everything else (RMS, a_w, VDV,
/// the weighted peak and crest factor) from `period_means`, the signal's mean over each period
/// between two samples (period_means() of its velocity). One sample, read just after the force
/// changed, is not the period: it reads an active controller's a_w 3-4% low at 1 kHz and more
/// at slower rates; the means are the continuous signal, low-passed by a period's average
/// (|sinc(pi f T)| >= 0.98 to 100 Hz at 1 kHz, Wk's band), whatever the controller rate.
AccelerationMetrics acceleration_metrics(std::span<const double> samples,
                                         std::span<const double> period_means, double fs_hz);
/// (v[k+1] - v[k]) fs for each of the periods between samples of a velocity: its derivative's
/// exact mean over each (size - 1 values).
std::vector<double> period_means(std::span<const double> velocity, double fs_hz);

/// ISO 2631-1 Annex C, the reactions to a_w in public transport. The standard's ranges overlap;
/// each label holds up to the upper end of its range: < 0.315 not uncomfortable, < 0.63 a little
/// uncomfortable, < 1 fairly uncomfortable, < 1.6 uncomfortable, < 2.5 very uncomfortable, else
/// extremely uncomfortable.
std::string comfort_label(double aw) noexcept;

double rms(std::span<const double> s) noexcept;

}  // namespace ridelab::metrics
