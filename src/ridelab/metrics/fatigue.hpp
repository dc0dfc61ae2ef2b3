#pragma once
// Fatigue of the goods: rainflow counting, the fatigue damage spectrum (FDS) and the shaker time
// that does the damage of a trip.
//
// Rainflow counting follows ASTM E1049-85 (reapproved 2017), section 5.4.4 (Fig. 6): the record
// is reduced to its turning points, ranges are compared three points at a time, a range that
// contains the starting point counts as a half cycle, and the ranges left at the end (the
// residue) count as half cycles. The record is not rearranged to start at its largest excursion
// (that is 5.4.5, for a history that repeats).
//
// The FDS (Lalanne, Mechanical Vibration and Shock Analysis, vol. 5 "Specification
// Development"; MIL-STD-810H Method 514.8, its annex on test time compression) is the damage, over
// frequency, of a family of linear single-degree-of-freedom systems mounted on the measured
// floor. For a natural frequency f (w = 2 pi f) and a quality factor Q (damping ratio
// zeta = 1 / (2 Q)), the relative displacement z of the mass obeys
//     z'' + 2 zeta w z' + w^2 z = -a(t),                     a the base acceleration,
// and the response used for the damage is the pseudo-acceleration y = -w^2 z, in the input's unit
// (g in, g out): y -> a well below resonance, |y| = Q |a| at resonance. The stress in the item
// is taken proportional to z, that is to y; the constant of proportionality is dropped.
//
// Damage is Miner's sum with Basquin's S-N curve N S^b = C, taken with C = 1:
//     D = sum_i n_i / N_i = sum_i n_i S_i^b,     S_i = range_i / 2 (the amplitude of y),
// n_i = 1 or 0.5 the rainflow count. The mean of each cycle is ignored (no Goodman correction),
// as in Lalanne's FDS. With C and the stress constant dropped the damage is relative: it means
// nothing alone, but the ratio of two FDS with the same b and Q (the test time below) does not
// depend on them. Absolute numbers scale with the unit: D in g^b.
//
// The fatigue exponent b defaults to 5, a middle value of the range reported for what fails in
// packaged goods: about 3 to 3.5 for welded or notched steel, 6.4 recommended by Steinberg
// (Vibration Analysis for Electronic Equipment) for electronic components' leads and solder
// joints, 9 to 10 for bare aluminium; values from 3 to 25 appear in the literature. The choice is
// not neutral: a larger b makes the largest cycles count more, and the equivalent test time of a
// trip rougher than the profile grows with b. Report b with every FDS and test time.
//
// The three FDS, and which one to use:
// - fds_rainflow: rainflow on each SDOF's response to the recorded acceleration, the reference
//   (any signal: transient, non-stationary, non-Gaussian).
// - fds_dirlik: from a PSD (a stationary Gaussian process), Dirlik's (1985) empirical
//   distribution of rainflow ranges from the response PSD's moments: the check on the rainflow
//   FDS and the FDS of a shaker profile given as a PSD. Against rainflow on Gaussian records
//   (fatigue_test.cpp, b = 5): 2 to 7% above it on white noise; on a truck-like profile (1-200
//   Hz) within 3% up to 35 Hz but 6 to 8% short of it from 44 to 76 Hz and 14% at 100 Hz, where
//   the SDOF's response is bimodal (the profile's 4-16 Hz plateau, seen quasi-statically, under
//   the resonance). A test time from a profile's Dirlik FDS is that much too long there.
// - fds_narrowband: from a PSD, Rayleigh peaks at the response's zero up-crossing rate (Bendat,
//   1964): an upper bound of the expected rainflow damage of a Gaussian process (Rychlik, 1993),
//   Dirlik's usually below it but not always (6% above for a Q = 10 SDOF on white noise 100
//   times its frequency wide). For white noise it is Miles' equation with Basquin's law in
//   closed form:
//     sigma^2 = (pi / 2) f Q G,   D = f T (sqrt(2) sigma)^b Gamma(1 + b / 2).
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "ridelab/metrics/spectrum.hpp"

namespace ridelab::metrics {

/// The fatigue exponent used when none is given (see above).
inline constexpr double kFatigueExponentDefault = 5.0;
/// The quality factor used when none is given: Q = 10 (zeta = 5%), the FDS's usual value, as for
/// the shock response spectrum.
inline constexpr double kFdsQualityFactorDefault = 10.0;

struct RainflowCycle {
  double range = 0;  ///< |peak - valley|, in the signal's unit
  double mean = 0;   ///< (peak + valley) / 2
  double count = 1;  ///< 1 (a closed cycle) or 0.5 (a half cycle)
};

/// The peaks and valleys of x (plateaus collapsed), ends included. A plateau (equal samples in a
/// row) is one point; a plateau inside a monotone stretch is not a turning point. Empty for an
/// empty x; one point for a constant x; the two ends for a monotone x. Throws
/// std::invalid_argument for a non-finite sample.
std::vector<double> turning_points(std::span<const double> x);

/// ASTM E1049-85 (reapproved 2017) section 5.4.4 rainflow counting of x (reduced by
/// turning_points first); the residue's ranges count as half cycles. Cycles in the order they
/// are counted (the residue last, in time order). O(n). Throws like turning_points().
std::vector<RainflowCycle> rainflow(std::span<const double> x);

/// Miner's damage of the cycles with Basquin's N S^b = 1: sum count * (range / 2)^b.
double miner_damage(std::span<const RainflowCycle> cycles, double b);

/// How each oscillator of an FDS meets the start of the record.
/// - rest: it starts at rest and every cycle counts. Exact for a record that starts from rest
///   (a simulation from rest on a flat road before its bump, a shock test): the input was 0 before.
/// - settled: the record is a window of a longer motion (a logger's record, a run on a random
///   road). An oscillator started at rest on it rings with a transient that the motion before the
///   record would have cancelled: the record's first samples switch on abruptly, and a slow
///   oscillator, whose own steady response is small where the input has little power (1-1.5 Hz
///   under a truck profile's 4-16 Hz plateau), is kicked far above it; at b = 5 a few such cycles
///   outweigh minutes of steady ones. So each oscillator still starts at rest, but its cycles are
///   counted only after kFdsSettlingTimeConstants envelope time constants Q / (pi f) (3 s at 1 Hz,
///   Q = 10: the transient left is e^-3 = 5% of its size, 3e-7 of its damage at b = 5), at most
///   half the record, and the damage counted is scaled by the record's length over the length
///   counted: the FDS stays the damage over duration_s of a stationary motion.
enum class FdsStart { rest, settled };
/// Envelope time constants Q / (pi f) an FDS oscillator settles for (FdsStart::settled).
inline constexpr double kFdsSettlingTimeConstants = 3;
/// The time an oscillator of natural frequency f_hz and quality factor q is left to settle on a
/// record of duration_s (FdsStart::settled): kFdsSettlingTimeConstants q / (pi f), at most half
/// the record.
double fds_settling_time_s(double f_hz, double q, double duration_s);

struct FatigueDamageSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> damage;  ///< Miner damage of each SDOF over duration_s (see above)
  double b = kFatigueExponentDefault, q = kFdsQualityFactorDefault, duration_s = 0;
  FdsStart start = FdsStart::rest;  ///< how the oscillators met the record's start (rainflow)
};
/// "rest" or "settled".
const char* to_string(FdsStart start) noexcept;

/// The pseudo-acceleration y = -(2 pi f)^2 z of the SDOF (f, q) on the base acceleration accel
/// sampled at fs_hz, by the exact discretisation of the SDOF for an input that is linear between
/// samples (ramp invariant, as Smallwood's 1981 SRS filter, here in state-space form):
/// x[n+1] = Phi x[n] + G0 a[n] + G1 a[n+1], x = (z, z'),
/// Phi, G0 and G1 from one matrix exponential. Exact to rounding for a piecewise-linear input.
/// The SDOF starts at rest (z = z' = 0: the input was 0 before the record), the convention of
/// the SRS filter too. A random first sample is then a one-sample impulse, not a step (starting
/// at its static equilibrium would ring every slow oscillator at its size for Q / (pi f) s);
/// an offset in the record (gravity in a logger's channel) is a step: remove it first, as
/// cargo_protection() removes the median. On a record already in motion the rest start still
/// lacks the relative velocity the motion before gave the oscillator, and it rings with it: see
/// FdsStart::settled, which fds_rainflow() offers.
/// Throws like fds_rainflow().
std::vector<double> sdof_pseudo_acceleration(std::span<const double> accel, double fs_hz,
                                             double f_hz, double q);

/// The FDS of a record: for each frequency, rainflow (ASTM E1049 5.4.4) of the SDOF's
/// pseudo-acceleration (sdof_pseudo_acceleration) and Miner's sum with exponent b. duration_s is
/// the record's length, size / fs_hz; `start` says how the oscillators meet the record's start
/// (FdsStart above; with settled, the damage of the cycles counted times duration_s over the
/// time counted). A sampled response's peaks fall short of the true ones by
/// up to 1 - cos(pi f / fs) in amplitude: keep fs above 20 f (1.2% at most, about 6% of damage at
/// b = 5 in the worst case, a third of it on average) and above 40 f for a comparison at the
/// percent level. Throws FieldError "b" (b <= 0 or not finite), "q" (q <= 0.5 or not finite),
/// "to_hz" (a frequency at or beyond fs_hz / 2, +inf), "from_hz" (a frequency <= 0 or NaN);
/// std::invalid_argument for fs_hz not positive and finite or a non-finite sample.
FatigueDamageSpectrum fds_rainflow(std::span<const double> accel, double fs_hz,
                                   std::span<const double> frequency_hz,
                                   double q = kFdsQualityFactorDefault,
                                   double b = kFatigueExponentDefault,
                                   FdsStart start = FdsStart::rest);

/// The spectral moments of an SDOF's response: m_k = integral of f^k |H(f)|^2 G(f) df [unit^2
/// Hz^k], f in Hz, |H|^2 = 1 / ((1 - r^2)^2 + (r / Q)^2), r = f / f_n (the pseudo-acceleration's
/// transmissibility), G the input's one-sided PSD. G is taken as linear in f between the
/// spectrum's points (sample a log-log profile finely) and 0 outside them. The integral runs on
/// the spectrum's points refined near f_n (steps of f_n / (16 Q) at resonance, a sixteenth of the
/// distance to f_n away from it), by Simpson's rule on each step: for a flat G it reproduces the
/// closed form m0 = (pi / 2) f_n Q G to 1.1e-7 when the spectrum spans the resonance widely.
struct SpectralMoments {
  double m0 = 0, m1 = 0, m2 = 0, m4 = 0;
};
SpectralMoments sdof_response_moments(const Spectrum& psd, double f_hz, double q);

/// Bendat's narrow-band damage of a Gaussian response with these moments over duration_s:
/// Rayleigh amplitudes at the zero up-crossing rate nu0 = sqrt(m2 / m0),
///   D = nu0 T (sqrt(2 m0))^b Gamma(1 + b / 2).   0 when m0 = 0.
double narrowband_damage(const SpectralMoments& m, double b, double duration_s);

/// Dirlik's (1985) damage of a Gaussian response with these moments over duration_s. With
/// x_m = (m1 / m0) sqrt(m2 / m4), gamma = m2 / sqrt(m0 m4) (the irregularity factor),
///   D1 = 2 (x_m - gamma^2) / (1 + gamma^2),   R = (gamma - x_m - D1^2) / (1 - gamma - D1 + D1^2),
///   D2 = (1 - gamma - D1 + D1^2) / (1 - R),   D3 = 1 - D1 - D2,
///   Q_d = 1.25 (gamma - D3 - D2 R) / D1,
/// the rainflow ranges S = 2 sqrt(m0) Z have the density (in Z)
///   p(Z) = D1 / Q_d e^(-Z / Q_d) + D2 Z / R^2 e^(-Z^2 / (2 R^2)) + D3 Z e^(-Z^2 / 2),
/// at the peak rate nu_p = sqrt(m4 / m2); the amplitude is S / 2 = sqrt(m0) Z, so
///   D = nu_p T m0^(b/2) [D1 Q_d^b Gamma(1 + b) + 2^(b/2) Gamma(1 + b/2) (D2 |R|^b + D3)].
/// A response so narrow that 1 - gamma < 1e-6 is Rayleigh (D3 = 1): narrowband_damage() at
/// nu_p. 0 when m0 = 0.
double dirlik_damage(const SpectralMoments& m, double b, double duration_s);

/// The FDS from a one-sided PSD of the input (units^2/Hz) over duration_s, by Dirlik's (1985)
/// empirical range distribution on the SDOF response PSD |H|^2 G (sdof_response_moments,
/// dirlik_damage). Throws FieldError "b", "q", "from_hz" as fds_rainflow(), "to_hz" for a
/// frequency beyond the spectrum's last point (its Nyquist frequency); std::invalid_argument
/// for a spectrum with fewer than 2 points, sizes that differ, frequencies not increasing, a
/// negative or non-finite PSD value, or duration_s not positive and finite.
FatigueDamageSpectrum fds_dirlik(const Spectrum& psd, std::span<const double> frequency_hz,
                                 double q, double b, double duration_s);
/// The same with Rayleigh peaks (narrowband_damage, Bendat): for white noise it is Miles' closed
/// form above. Throws like fds_dirlik().
FatigueDamageSpectrum fds_narrowband(const Spectrum& psd, std::span<const double> frequency_hz,
                                     double q, double b, double duration_s);

/// The shaker time at a profile that does the same damage as the trip at every frequency of
/// the band (Miner, Basquin; the FDS envelope criterion of MIL-STD-810H 514.8 / Lalanne vol. 5):
/// T = max over f of D_trip(f) / d_profile(f), d_profile = profile damage / its duration_s
/// (the profile's damage per second). Where the profile does no damage the ratio is +inf if the
/// trip does some (no time at that profile reproduces it) and 0 if neither does.
struct TestTimeEquivalence {
  double test_time_s = 0;
  double governing_frequency_hz = 0;  ///< where the max is reached (the first, on ties)
  double trip_duration_s = 0;
  /// Trip time whose damage one test minute does: 60 trip_duration_s / test_time_s (inf for a
  /// test time of 0, 0 for an infinite one).
  double trip_s_per_test_minute = 0;
  std::vector<double> ratio;  ///< D_trip(f) / d_profile(f) [s], per frequency
};
/// Throws std::invalid_argument when the two grids differ (sizes or any frequency by more than
/// 1e-9 relative), when they are empty, when b or q differ (damage with different exponents does
/// not compare), or when the profile's duration_s is not positive.
TestTimeEquivalence equivalent_test_time(const FatigueDamageSpectrum& trip,
                                         const FatigueDamageSpectrum& profile_per_second);

/// A Gaussian time history with a given one-sided PSD, psd_at(f) in units^2/Hz, n =
/// round(fs_hz duration_s) samples. The method: M, the smallest power of two >= n; components
/// at f_k = k fs / M for 0 < k < M / 2, each a cosine of amplitude sqrt(2 psd_at(f_k) fs / M)
/// and a uniform random phase (std::mt19937_64 seeded with seed, 53 bits per phase: the same
/// record on every platform), summed by one inverse FFT; the first n samples. The amplitudes are
/// exact, so when n = M the record's mean square is the PSD summed over the grid exactly; its
/// values are Gaussian by the central limit theorem (many components), its mean is 0. Periodic
/// with period M / fs. Throws std::invalid_argument for fs_hz or duration_s not positive and
/// finite, fewer than 2 samples, or a psd_at value that is negative or not finite.
std::vector<double> gaussian_time_history(const std::function<double(double)>& psd_at, double fs_hz,
                                          double duration_s, std::uint64_t seed);

}  // namespace ridelab::metrics
