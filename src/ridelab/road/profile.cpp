#include "ridelab/road/profile.hpp"

#include "ridelab/road/evaluate_many.hpp"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <variant>

#include "ridelab/kind_names.hpp"
#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Profile& p) {
  // each alternative's own validate() (an exact match, not this one by conversion to Profile)
  std::visit([](const auto& r) { validate(r); }, p);
}

namespace {

// The road of one kind of profile at time t, the kind's at() (inline in its header):
// evaluate()'s and evaluate_many()'s one definition.
struct RoadAt {
  double t;
  template <class T>
  model::RoadInput operator()(const T& r) const noexcept {
    return at(r, t);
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

using detail::num;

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
