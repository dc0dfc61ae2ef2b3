#include "ridelab/road/content.hpp"

#include <algorithm>
#include <vector>

#include "ridelab/field_error.hpp"

namespace ridelab::road {
namespace {

// the median spacing of a table's rows, in time
double median_spacing_s(const Table& t) {
  std::vector<double> d;
  d.reserve(t.abscissa.size());
  for (std::size_t i = 1; i < t.abscissa.size(); ++i)
    d.push_back(t.abscissa[i] - t.abscissa[i - 1]);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double median = d[d.size() / 2];
  return t.spatial ? median / t.speed_m_per_s : median;
}

std::string at_most(const char* key, double v) {
  return std::string("road.") + key + " <= " + shown_number(v);
}
std::string at_least(const char* key, double v) {
  return std::string("road.") + key + " >= " + shown_number(v);
}

}  // namespace

Content content(const Profile& p) {
  return std::visit(
      [](const auto& r) -> Content {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, Step>) {
          return {};
        } else if constexpr (std::is_same_v<T, Ramp>) {
          return {1 / (2 * r.duration_s), "duration_s", "the ramp's rise taken as half a period"};
        } else if constexpr (std::is_same_v<T, Bump>) {
          return {r.speed_m_per_s / r.length_m, "length_m",
                  "the bump's cosine (length_m at speed_m_per_s)"};
        } else if constexpr (std::is_same_v<T, Pothole>) {
          return {r.speed_m_per_s / (2 * r.edge_m), "edge_m",
                  "the pothole's half-cosine edges (edge_m at speed_m_per_s)"};
        } else if constexpr (std::is_same_v<T, SpeedBump>) {
          return {r.speed_m_per_s / (2 * r.ramp_m), "ramp_m",
                  "the speed bump's half-cosine ramps (ramp_m at speed_m_per_s)"};
        } else if constexpr (std::is_same_v<T, Sine>) {
          return {r.frequency_hz, "frequency_hz", "the sine's frequency"};
        } else if constexpr (std::is_same_v<T, Iso8608Road>) {
          const double n_max = r.profile ? r.profile->spec().n_max : Iso8608Spec{}.n_max;
          return {n_max * r.speed_m_per_s, "speed_m_per_s",
                  "the ISO 8608 road's shortest wavelength (1 / n_max = " +
                      shown_number(1 / n_max) + " m) at speed_m_per_s"};
        } else {
          const double dt = median_spacing_s(r);
          if (!(dt > 0)) return {};
          return {1 / (2 * dt), "file",
                  "the Nyquist frequency of the profile's rows, " + shown_number(dt) +
                      " s apart (the median" + (r.spatial ? ", at speed_m_per_s)" : ")")};
        }
      },
      p);
}

std::string content_remedies(const Profile& p, double f) {
  return std::visit(
      [f](const auto& r) -> std::string {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, Step>) {
          return "";
        } else if constexpr (std::is_same_v<T, Ramp>) {
          return at_least("duration_s", 1 / (2 * f));
        } else if constexpr (std::is_same_v<T, Bump>) {
          return at_least("length_m", r.speed_m_per_s / f) + ", or " +
                 at_most("speed_m_per_s", f * r.length_m);
        } else if constexpr (std::is_same_v<T, Pothole>) {
          return at_least("edge_m", r.speed_m_per_s / (2 * f)) + ", or " +
                 at_most("speed_m_per_s", 2 * f * r.edge_m);
        } else if constexpr (std::is_same_v<T, SpeedBump>) {
          return at_least("ramp_m", r.speed_m_per_s / (2 * f)) + ", or " +
                 at_most("speed_m_per_s", 2 * f * r.ramp_m);
        } else if constexpr (std::is_same_v<T, Sine>) {
          return at_most("frequency_hz", f);
        } else if constexpr (std::is_same_v<T, Iso8608Road>) {
          const double n_max = r.profile ? r.profile->spec().n_max : Iso8608Spec{}.n_max;
          return at_most("speed_m_per_s", f / n_max) + " (" + shown_number(3.6 * f / n_max) +
                 " km/h), or " + at_most("n_max", f / r.speed_m_per_s);
        } else {
          const double rows_apart = 1 / (2 * f);
          if (r.spatial)
            return "rows at least " + shown_number(rows_apart * r.speed_m_per_s) +
                   " m apart in road.file, or " +
                   at_most("speed_m_per_s", r.speed_m_per_s * f / content(r).highest_hz);
          return "rows at least " + shown_number(rows_apart) + " s apart in road.file";
        }
      },
      p);
}

}  // namespace ridelab::road
