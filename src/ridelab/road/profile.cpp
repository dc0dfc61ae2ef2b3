#include "ridelab/road/profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "ridelab/field_error.hpp"

namespace ridelab::road {
namespace {

constexpr double kPi = std::numbers::pi;

bool finite(double v) {
  return std::isfinite(v);
}

// half-cosine rise from 0 to 1 over [0, 1] and its derivative
double rise(double u) {
  return 0.5 * (1 - std::cos(kPi * u));
}
double rise_rate(double u) {
  return 0.5 * kPi * std::sin(kPi * u);
}

// A plateau of `height` and `length` with half-cosine edges of `edge`, at distance s into it,
// driven at v: height and dW/dt.
model::RoadInput plateau(double height, double length, double edge, double s, double v) {
  if (s <= 0 || s >= length) return {0.0, 0.0};
  if (s < edge) return {height * rise(s / edge), height * rise_rate(s / edge) * v / edge};
  if (s > length - edge) {
    const double u = (length - s) / edge;
    return {height * rise(u), -height * rise_rate(u) * v / edge};
  }
  return {height, 0.0};
}

}  // namespace

void validate(const Profile& p) {
  // the fields as a scenario's [road] spells them; each message shows the value it got
  const auto any = [](const char* field, double v) {
    if (!finite(v)) throw FieldError(field, "must be a finite number, got " + shown_number(v));
  };
  const auto positive = [](const char* field, double v) {
    if (!finite(v) || !(v > 0)) throw FieldError(field, "must be > 0, got " + shown_number(v));
  };
  const auto edge = [](const char* field, double v, double length) {
    if (!finite(v) || !(v > 0) || 2 * v > length)
      throw FieldError(field, "must be > 0 and at most half of length_m (" + shown_number(length) +
                                  "), got " + shown_number(v));
  };
  std::visit(
      [&](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, Step> || std::is_same_v<T, Ramp>) {
          any("height_m", r.height_m);
          if (!finite(r.start_s) || r.start_s < 0)
            throw FieldError("start_s", "must be >= 0, got " + shown_number(r.start_s));
          if constexpr (std::is_same_v<T, Ramp>) positive("duration_s", r.duration_s);
        } else if constexpr (std::is_same_v<T, Bump>) {
          any("height_m", r.height_m);
          positive("length_m", r.length_m);
          any("start_m", r.start_m);
          positive("speed_m_per_s", r.speed_m_per_s);
        } else if constexpr (std::is_same_v<T, Pothole>) {
          positive("depth_m", r.depth_m);
          positive("length_m", r.length_m);
          edge("edge_m", r.edge_m, r.length_m);
          any("start_m", r.start_m);
          positive("speed_m_per_s", r.speed_m_per_s);
        } else if constexpr (std::is_same_v<T, Sine>) {
          any("amplitude_m", r.amplitude_m);
          positive("frequency_hz", r.frequency_hz);
          any("phase_rad", r.phase_rad);
        } else if constexpr (std::is_same_v<T, SpeedBump>) {
          any("height_m", r.height_m);
          positive("length_m", r.length_m);
          edge("ramp_m", r.ramp_m, r.length_m);
          any("start_m", r.start_m);
          positive("speed_m_per_s", r.speed_m_per_s);
        } else if constexpr (std::is_same_v<T, Iso8608Road>) {
          positive("speed_m_per_s", r.speed_m_per_s);
          if (!r.profile) throw FieldError("class", "the ISO 8608 profile was not generated");
        } else {
          if (r.abscissa.size() < 2 || r.abscissa.size() != r.height_m.size())
            throw FieldError("file", "a road table needs at least two rows, got " +
                                         std::to_string(r.abscissa.size()));
          if (r.spatial) positive("speed_m_per_s", r.speed_m_per_s);
        }
      },
      p);
}

model::RoadInput evaluate(const Profile& p, double t) noexcept {
  return std::visit(
      [t](const auto& r) -> model::RoadInput {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, Step>) {
          return {t >= r.start_s ? r.height_m : 0.0, 0.0};
        } else if constexpr (std::is_same_v<T, Ramp>) {
          if (t <= r.start_s) return {0.0, 0.0};
          if (t >= r.start_s + r.duration_s) return {r.height_m, 0.0};
          return {r.height_m * (t - r.start_s) / r.duration_s, r.height_m / r.duration_s};
        } else if constexpr (std::is_same_v<T, Bump>) {
          const double u = (r.speed_m_per_s * t - r.start_m) / r.length_m;
          if (u <= 0 || u >= 1) return {0.0, 0.0};
          // W = h/2 (1 - cos(2 pi u))
          return {0.5 * r.height_m * (1 - std::cos(2 * kPi * u)),
                  r.height_m * kPi * std::sin(2 * kPi * u) * r.speed_m_per_s / r.length_m};
        } else if constexpr (std::is_same_v<T, Pothole>) {
          return plateau(-r.depth_m, r.length_m, r.edge_m, r.speed_m_per_s * t - r.start_m,
                         r.speed_m_per_s);
        } else if constexpr (std::is_same_v<T, SpeedBump>) {
          return plateau(r.height_m, r.length_m, r.ramp_m, r.speed_m_per_s * t - r.start_m,
                         r.speed_m_per_s);
        } else if constexpr (std::is_same_v<T, Iso8608Road>) {
          double h = 0, slope = 0;
          r.profile->at(r.speed_m_per_s * t, h, slope);
          return {h, slope * r.speed_m_per_s};
        } else if constexpr (std::is_same_v<T, Sine>) {
          const double w = 2 * kPi * r.frequency_hz;
          return {r.amplitude_m * std::sin(w * t + r.phase_rad),
                  r.amplitude_m * w * std::cos(w * t + r.phase_rad)};
        } else {
          const double s = r.spatial ? r.speed_m_per_s * t : t;
          const double scale = r.spatial ? r.speed_m_per_s : 1.0;
          const auto& a = r.abscissa;
          if (s <= a.front()) return {r.height_m.front(), 0.0};
          if (s >= a.back()) return {r.height_m.back(), 0.0};
          const auto it = std::upper_bound(a.begin(), a.end(), s);
          const std::size_t i = static_cast<std::size_t>(it - a.begin()) - 1;
          const double slope = (r.height_m[i + 1] - r.height_m[i]) / (a[i + 1] - a[i]);
          return {r.height_m[i] + slope * (s - a[i]), slope * scale};
        }
      },
      p);
}

Table read_table_csv(const std::string& path, double speed_m_per_s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the road profile");
  Table t;
  t.speed_m_per_s = speed_m_per_s;
  std::string line;
  std::size_t n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      std::string h = line;
      h.erase(std::remove(h.begin(), h.end(), ' '), h.end());
      if (h == "t_s,height_m")
        t.spatial = false;
      else if (h == "x_m,height_m")
        t.spatial = true;
      else
        throw std::runtime_error(path + ":" + std::to_string(n) +
                                 ": expected the header 't_s,height_m' or 'x_m,height_m'");
      continue;
    }
    std::stringstream ss(line);
    double a = 0, h = 0;
    char comma = 0;
    if (!(ss >> a >> comma >> h) || comma != ',' || !std::isfinite(a) || !std::isfinite(h))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected two numbers 'a,h'");
    if (!t.abscissa.empty() && !(a > t.abscissa.back()))
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": the first column must be strictly increasing");
    t.abscissa.push_back(a);
    t.height_m.push_back(h);
  }
  if (t.abscissa.size() < 2)
    throw std::runtime_error(path + ": a road profile needs at least two rows");
  return t;
}

std::string kind_name(const Profile& p) {
  static const char* names[] = {"step", "ramp", "bump",       "pothole",
                                "sine", "csv",  "speed_bump", "iso8608"};
  return names[p.index()];
}

}  // namespace ridelab::road
