#include "ridelab/model/iso2631_wk.hpp"

#include <cmath>
#include <numbers>

namespace ridelab::model {
namespace {

constexpr double kPi = std::numbers::pi;
// ISO 2631-1 Table A.2, Wk
constexpr double f1 = 0.4, f2 = kWkBandLimit_hz, f3 = 12.5, f4 = 12.5, q4 = 0.63, f5 = 2.37,
                 q5 = 0.91, f6 = 3.35, q6 = 0.91;
const double q1 = 1 / std::sqrt(2.0);

double w(double f) {
  return 2 * kPi * f;
}

}  // namespace

std::vector<WkSection> wk_sections(bool band_limit) {
  std::vector<WkSection> s;
  s.push_back({1, 0, 0, 1, w(f1) / q1, w(f1) * w(f1), f1});  // high pass
  if (band_limit) s.push_back({0, 0, w(f2) * w(f2), 1, w(f2) / q1, w(f2) * w(f2), f2});
  s.push_back({0, 1 / w(f3), 1, 1 / (w(f4) * w(f4)), 1 / (q4 * w(f4)), 1, f4});  // transition
  const double g = (w(f5) / w(f6)) * (w(f5) / w(f6));                            // upward step
  s.push_back(
      {g / (w(f5) * w(f5)), g / (q5 * w(f5)), g, 1 / (w(f6) * w(f6)), 1 / (q6 * w(f6)), 1, f6});
  return s;
}

}  // namespace ridelab::model
