#include "ridelab/road/iso8608.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"

namespace ridelab::road {

double iso8608_gd_n0(char c) {
  if (c < 'A' || c > 'H') throw std::invalid_argument("the ISO 8608 class must be A ... H");
  return 16e-6 * std::pow(4.0, c - 'A');
}

double iso8608_psd(char c, double n) {
  const double r = n / 0.1;
  return iso8608_gd_n0(c) / (r * r);
}

double Iso8608Spec::grid_points() const noexcept {
  double m = 2;
  while (m * step_m < length_m && m < 0x1p62)
    m *= 2;
  return m;
}

void Iso8608Spec::validate(const FieldSpelling& spelling) const {
  // each field as the caller spells it ([road]'s keys by default)
  const auto f = [&spelling](const char* field) { return spell(spelling, field); };
  const auto require = [](bool ok, const char* field, const std::string& what) {
    if (!ok) throw FieldError(field, what);
  };
  const auto num = [](double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  };
  require(road_class >= 'A' && road_class <= 'H', "class", f("class") + " must be one of A ... H");
  require(std::isfinite(length_m) && length_m > 0 && length_m <= 1e6, "length_m",
          f("length_m") + " must be > 0 and at most 1000 km");
  require(std::isfinite(n_min) && n_min > 0, "n_min", f("n_min") + " must be > 0");
  require(std::isfinite(n_max) && n_max > n_min, "n_max", f("n_max") + " must be > " + f("n_min"));
  require(std::isfinite(step_m) && step_m > 0 && step_m < 0.5 / n_max, "step_m",
          f("step_m") + " must be > 0 and below 1 / (2 n_max) = " + std::to_string(0.5 / n_max) +
              " m, to resolve the shortest wavelength");
  require(length_m * n_min >= 1, "length_m",
          f("length_m") + " must be at least 1 / n_min = " + std::to_string(1 / n_min) +
              " m, so that the longest wavelength fits");
  const double m = grid_points(), max = static_cast<double>(kIso8608MaxGridPoints);
  // 3 significant digits, rounded the way that keeps the suggestion within the limit
  const auto round3 = [](double v, bool up) {
    const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
    return (up ? std::ceil(v / unit) : std::floor(v / unit)) * unit;
  };
  require(m <= max, "length_m",
          f("length_m") + " / " + f("step_m") + " = " + num(length_m) + " m / " + num(step_m) +
              " m needs a grid of " + std::to_string(static_cast<long long>(m)) +
              " points (rounded up to a power of two), about " +
              num(std::ceil(m * kIso8608BytesPerPoint / 1e8) / 10) +
              " GB of memory to generate; the limit is " + std::to_string(kIso8608MaxGridPoints) +
              " points (about " + num(std::ceil(max * kIso8608BytesPerPoint / 1e8) / 10) +
              " GB): make " + f("step_m") + " at least " + num(round3(length_m / max, true)) +
              " m or " + f("length_m") + " at most " + num(round3(max * step_m, false)) + " m");
}

Iso8608Profile::Iso8608Profile(const Iso8608Spec& spec) : spec_(spec) {
  spec_.validate();
  const auto m = static_cast<std::size_t>(spec_.grid_points());
  dx_ = spec_.step_m;
  const double period = dx_ * static_cast<double>(m);
  const double dn = 1.0 / period;
  // phases: the top 53 bits of a 64-bit Mersenne twister, the same on every platform
  std::mt19937_64 rng(spec_.seed);
  const double two_pi = 2 * std::numbers::pi;
  std::vector<std::complex<double>> z(m), t;
  std::size_t lo = m, hi = 0;  // the band's coefficients, i in [lo, hi)
  for (std::size_t i = 1; i < m / 2; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double n = static_cast<double>(i) * dn;
    if (n < spec_.n_min || n > spec_.n_max) continue;
    const double amp = std::sqrt(2 * iso8608_psd(spec_.road_class, n) * dn);
    z[i] = std::polar(amp, two_pi * u);  // A cos(2 pi n x + phi) = Re(c e^{..})
    lo = std::min(lo, i);
    hi = i + 1;
  }
  throw_if_interrupted();
  // One spectrum, transformed twice (heights, then in place its derivative): the peak memory is
  // two complex vectors and the two grids (kIso8608BytesPerPoint).
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);  // inv() without the 1/m factor
  fft.inv(t, z);
  h_.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    h_[k] = t[k].real();
  throw_if_interrupted();
  for (std::size_t i = lo; i < hi; ++i)
    z[i] *= std::complex<double>(0, two_pi * (static_cast<double>(i) * dn));  // its derivative
  fft.inv(t, z);
  d_.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    d_[k] = t[k].real();
}

void Iso8608Profile::at(double x, double& height, double& slope) const noexcept {
  const double period = period_m();
  double s = std::fmod(x, period);
  if (s < 0) s += period;
  const double fk = std::floor(s / dx_);
  std::size_t k = static_cast<std::size_t>(fk);
  if (k >= h_.size()) k = h_.size() - 1;
  const std::size_t k1 = k + 1 == h_.size() ? 0 : k + 1;
  const double u = s / dx_ - static_cast<double>(k);
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
               h11 = u3 - u2;
  height = h00 * h_[k] + h10 * dx_ * d_[k] + h01 * h_[k1] + h11 * dx_ * d_[k1];
  const double g00 = 6 * u2 - 6 * u, g10 = 3 * u2 - 4 * u + 1, g01 = -6 * u2 + 6 * u,
               g11 = 3 * u2 - 2 * u;
  slope = (g00 * h_[k] + g01 * h_[k1]) / dx_ + g10 * d_[k] + g11 * d_[k1];
}

}  // namespace ridelab::road
