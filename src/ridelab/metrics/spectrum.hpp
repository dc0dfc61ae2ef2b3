#pragma once
// Power spectral density by Welch's method (Hann window, 50% overlap, mean removed per
// segment; one-sided, units^2 per unit of frequency), and the RMS in a band from it.
#include <cstddef>
#include <span>
#include <vector>

namespace ridelab::metrics {

struct Spectrum {
  std::vector<double> f;    ///< frequencies, 0 ... fs/2
  std::vector<double> psd;  ///< one-sided PSD at f
  double df = 0;
};

/// `segment` samples per segment (a power of two is fastest); when the signal is shorter, one
/// segment of its length. Throws std::invalid_argument for fewer than 8 samples or fs <= 0.
Spectrum welch(std::span<const double> x, double fs, std::size_t segment);

/// The periodogram of the whole record (rectangular window, mean removed, zero-padded to a
/// power of two), scaled so that the PSD integrates to the mean square: right for transients,
/// which a window would weigh down at the ends. Throws like welch().
Spectrum periodogram(std::span<const double> x, double fs);

/// sqrt of the PSD integrated over [lo, hi].
double band_rms(const Spectrum& s, double lo, double hi) noexcept;

}  // namespace ridelab::metrics
