#include "ridelab/road/profile.hpp"

#include "ridelab/road/evaluate_many.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "ridelab/text.hpp"

#include "ridelab/field_error.hpp"
#include "ridelab/kind_names.hpp"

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

namespace {

// The road of one kind of profile at time t: evaluate()'s and evaluate_many()'s one definition.
struct RoadAt {
  double t;
  template <class T>
  model::RoadInput operator()(const T& r) const noexcept {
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
  }
};

}  // namespace

model::RoadInput evaluate(const Profile& p, double t) noexcept {
  return std::visit(RoadAt{t}, p);
}

void evaluate_many(const Profile& p, std::span<const double> times_s, model::RoadInput* out,
                   std::size_t stride) noexcept {
  std::visit(
      [&](const auto& r) {
        for (std::size_t i = 0; i < times_s.size(); ++i)
          out[i * stride] = RoadAt{times_s[i]}(r);
      },
      p);
}

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = line.find(',', b);
    out.push_back(
        trim_blanks(std::string_view(line).substr(b, e == std::string::npos ? e : e - b)));
    if (e == std::string::npos) return out;
    b = e + 1;
  }
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

Table read_table_csv(const std::string& path, double speed_m_per_s) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw TableError(path + ": is a directory, not a road profile (CSV file)");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw TableError(path + ": is not a regular file; expected a road profile (CSV file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableError(path + ": cannot open the road profile");
  return read_table_csv(in, path, speed_m_per_s);
}

Table read_table_csv(std::istream& in, const std::string& path, double speed_m_per_s) {
  Table t;
  t.speed_m_per_s = speed_m_per_s;
  std::string line;
  std::size_t n = 0;
  bool header = false;
  std::string names[2];
  const auto at = [&](std::size_t line_no) { return path + ":" + std::to_string(line_no) + ": "; };
  for (LineStatus st; (st = read_text_line(in, line, kMaxTableLineBytes)) != LineStatus::end;) {
    ++n;
    if (st == LineStatus::too_long)
      throw TableError(at(n) + "the line is longer than " + std::to_string(kMaxTableLineBytes) +
                       " bytes: not a road profile (CSV text)");
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string trimmed = trim_blanks(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> f = split_fields(line);
    if (!header) {
      header = true;
      for (auto& name : f)
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
          name = trim_blanks(std::string_view(name).substr(1, name.size() - 2));
      if (f.size() != 2 || (f[0] != "t_s" && f[0] != "x_m") || f[1] != "height_m")
        throw TableError(at(n) + "expected the header 't_s,height_m' or 'x_m,height_m', got " +
                         excerpt(line));
      t.spatial = f[0] == "x_m";
      names[0] = f[0];
      names[1] = f[1];
      continue;
    }
    if (f.size() != 2)
      throw TableError(at(n) + "expected 2 fields (" + names[0] + "," + names[1] + "), got " +
                       std::to_string(f.size()) + ": " + excerpt(line));
    double v[2];
    for (int c = 0; c < 2; ++c)
      if (!parse_finite(f[c], v[c]))
        throw TableError(at(n) + names[c] + ": " + excerpt(f[c]) + " is not a finite number");
    if (!(std::fabs(v[1]) <= kMaxTableHeight_m))
      throw TableError(at(n) + "height_m: " + num(v[1]) + " is beyond +-" + num(kMaxTableHeight_m) +
                       " m: not a road height (not in metres?)");
    if (!t.abscissa.empty() && !(v[0] > t.abscissa.back()))
      throw TableError(at(n) + names[0] + ": " + num(v[0]) + " after " + num(t.abscissa.back()) +
                       " on the row before; the first column must be strictly increasing");
    if (!t.abscissa.empty() &&
        !std::isfinite((v[1] - t.height_m.back()) / (v[0] - t.abscissa.back())))
      throw TableError(at(n) + names[0] + ": " + num(v[0]) + " is too close to " +
                       num(t.abscissa.back()) + " on the row before: the slope is beyond the " +
                       "range of a double");
    t.abscissa.push_back(v[0]);
    t.height_m.push_back(v[1]);
    if (t.first_line == 0) t.first_line = n;
    t.last_line = n;
  }
  if (in.bad()) throw TableError(path + ": read error");
  if (!header)
    throw TableError(path + ": the file is empty; expected the header 't_s,height_m' or " +
                     "'x_m,height_m' and at least two rows");
  if (t.abscissa.size() < 2)
    throw TableError(path + ": " + (t.abscissa.empty() ? "no rows" : "one row") +
                     " after the header; a road profile needs at least two");
  return t;
}

void check_covers(const Profile& p, double duration_s) {
  if (!std::isfinite(duration_s) || duration_s < 0)
    throw std::invalid_argument("simulation.duration_s must be a finite number >= 0");
  const double tolerance = 1 - 1e-9;  // a profile written with 9 digits still covers its run
  if (const auto* t = std::get_if<Table>(&p)) {
    if (t->abscissa.empty()) return;
    const double first = t->abscissa.front(), end = t->abscissa.back();
    // the run starts at t = 0 (x = 0): a profile starting after it would hold its first height,
    // as one ending early would hold its last; both are refused
    if (first > 1e-9 * (end - first)) {
      const std::string at = t->spatial ? "x = " + num(first) + " m" : "t = " + num(first) + " s";
      throw CoverageError("file",
                          "the profile starts at " + at + " but the run starts at " +
                              (t->spatial ? "x = 0 (t = 0)" : "t = 0") +
                              ", and the first height would be held: start the profile at " +
                              (t->spatial ? "x = 0 m" : "t = 0 s") + " or before (add a row)",
                          true);
    }
    if (!t->spatial) {
      if (end >= duration_s * tolerance) return;
      throw CoverageError(
          "file",
          "the profile ends at t = " + num(end) +
              " s but the run lasts until t = " + num(duration_s) +
              " s, and the last height would be held: extend the profile to t = " +
              num(duration_s) + " s" +
              (end > 0 ? " or set simulation.duration_s to at most " + num(end) : std::string()),
          false);
    }
    const double v = t->speed_m_per_s, driven = v * duration_s;
    if (!(v > 0) || end >= driven * tolerance) return;  // a bad speed is validate()'s to report
    throw CoverageError(
        "file",
        "the profile ends at x = " + num(end) + " m (t = " + num(end / v) + " s at " + num(v) +
            " m/s) but the run lasts until t = " + num(duration_s) + " s (x = " + num(driven) +
            " m), and the last height would be held: extend the profile to x = " + num(driven) +
            " m" +
            (end > 0 ? ", or set simulation.duration_s to at most " + num(end / v) +
                           " or road.speed_m_per_s to at most " + num(end / duration_s)
                     : std::string()),
        false);
  }
  if (const auto* r = std::get_if<Iso8608Road>(&p)) {
    const double v = r->speed_m_per_s, driven = v * duration_s;
    if (!r->profile || !(v > 0)) return;
    const double length = r->profile->spec().length_m;
    if (length >= driven * tolerance) return;
    throw CoverageError(
        "length_m",
        "the ISO 8608 profile is " + num(length) +
            " m long (its end is reached at t = " + num(length / v) + " s at " + num(v) +
            " m/s) but the run lasts until t = " + num(duration_s) + " s (x = " + num(driven) +
            " m), and the profile would repeat: set road.length_m to at least " + num(driven) +
            ", or leave it out (the default is the distance driven plus 10 m), or set "
            "simulation.duration_s to at most " +
            num(length / v),
        false);
  }
}

namespace {
// in Profile's order: the one list of road kind names (the scenario's [road] kind); a kind added
// to the variant without its name does not compile
constexpr const char* kProfileKinds[] = {"step", "ramp", "bump",       "pothole",
                                         "sine", "csv",  "speed_bump", "iso8608"};

const KindNames<Profile>& names() {
  static const KindNames<Profile> n(kProfileKinds);
  return n;
}
}  // namespace

const std::vector<std::string>& profile_kinds() {
  return names().names();
}

std::string kind_name(const Profile& p) {
  return names().of(p);
}

}  // namespace ridelab::road
