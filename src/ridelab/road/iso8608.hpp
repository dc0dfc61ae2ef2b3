#pragma once
// Random road profiles after ISO 8608: one-sided displacement PSD Gd(n) = Gd(n0) (n / n0)^-2,
// n0 = 0.1 cycle/m, for the classes A-H (the class means Gd(n0) = 16 ... 262144 x 1e-6 m^3).
// The profile is a sum of sinusoids at n_i = i / P (P the profile's period) over
// [n_min, n_max] with amplitudes sqrt(2 Gd(n_i) dn) and phases drawn from a seed, computed on a
// grid of step dx by inverse FFT with its exact slope, and read between the grid points by
// cubic Hermite interpolation: a C1 profile whose dh/dx is the true derivative of the road
// that is driven.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/spelling.hpp"

namespace ridelab::road {

/// The largest grid a profile may have (2^24 points: 335 km at the default 0.02 m step). The
/// generator holds about kIso8608BytesPerPoint bytes per grid point at its peak (two complex
/// spectra and the height and slope grids), so this bounds it to about 1.1 GB.
inline constexpr std::size_t kIso8608MaxGridPoints = std::size_t{1} << 24;
inline constexpr double kIso8608BytesPerPoint = 64;

struct Iso8608Spec {
  char road_class = 'C';   ///< A ... H
  double length_m = 1000;  ///< at least this long; the profile repeats after its period
  double step_m = 0.02;    ///< grid step; must resolve n_max (step < 1 / (2 n_max))
  std::uint64_t seed = 1;
  double n_min = 0.011;  ///< cycle/m, ISO 8608's range
  double n_max = 2.83;
  /// How a caller spells a field in its messages ("step_m" in [road], "--step-m" on the
  /// command line); empty: as [road] does.
  using FieldSpelling = Spelling;
  /// Throws FieldError (field_error.hpp) at the bad field, its message a whole sentence with
  /// every field spelled by `spelling` ("step_m must be > 0 and below ..."); a grid beyond
  /// kIso8608MaxGridPoints is refused with its size and the memory it would take.
  void validate(const FieldSpelling& spelling = {}) const;
  /// The number of grid points: length_m / step_m rounded up to a power of two (at least 2).
  /// The profile's period is grid_points() * step_m.
  double grid_points() const noexcept;
};

/// Gd(n0) of a class [m^3]: 16e-6 for A, x4 per class.
double iso8608_gd_n0(char road_class);
/// The class's PSD at n [m^3], zero outside [n_min, n_max] is not applied here.
double iso8608_psd(char road_class, double n);

/// The generated profile: heights and slopes on a grid, periodic.
class Iso8608Profile {
 public:
  /// Validates `spec` (std::invalid_argument) and generates the profile; throws Interrupted
  /// (interrupt.hpp) between its two transforms when Ctrl-C was pressed.
  explicit Iso8608Profile(const Iso8608Spec& spec);
  const Iso8608Spec& spec() const noexcept { return spec_; }
  double period_m() const noexcept { return dx_ * static_cast<double>(h_.size()); }
  /// Height [m] and slope dh/dx at x (any x: the profile repeats).
  void at(double x, double& height, double& slope) const noexcept;
  /// The grid values (x = k step).
  const std::vector<double>& heights() const noexcept { return h_; }

 private:
  Iso8608Spec spec_;
  double dx_ = 0;
  std::vector<double> h_, d_;  // height and slope at the grid points
};

}  // namespace ridelab::road
