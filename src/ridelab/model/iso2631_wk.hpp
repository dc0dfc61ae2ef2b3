#pragma once
// ISO 2631-1:1997's Wk frequency weighting (vertical, seated) as the standard defines it: four
// analogue second-order sections (Table A.2). It sits here, below control/ and metrics/, because
// both build on it: metrics/iso2631 makes the digital filter of a record from it, control/h2 the
// Wk states of its design model.
#include <vector>

namespace ridelab::model {

/// One analogue section of Wk: (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0), s in rad/s, and its
/// corner frequency (where a bilinear transform of it is prewarped).
struct WkSection {
  double n2, n1, n0, d2, d1, d0;
  double corner_hz;
};

/// The corner of Wk's band-limiting low pass.
inline constexpr double kWkBandLimit_hz = 100;

/// The standard's sections in cascade order: high pass (0.4 Hz, Butterworth), low pass
/// (kWkBandLimit_hz, Butterworth; left out unless `band_limit`), acceleration-velocity transition
/// (12.5 Hz, Q 0.63), upward step (2.37 Hz, Q 0.91 / 3.35 Hz, Q 0.91). With the low pass, their
/// product is Wk (metrics::wk_gain evaluates it).
std::vector<WkSection> wk_sections(bool band_limit = true);

}  // namespace ridelab::model
