// The road kinds, registered once: one reader per road::Profile alternative, found by the
// alternative's name in road::profile_kinds() (the one list of road kind names).
#include <algorithm>
#include <array>
#include <cmath>

#include "ridelab/scenario/kinds.hpp"

namespace ridelab::scenario::detail {
namespace {

using Context = const RoadContext&;

// A road in time has no speed of its own: `speed_m_per_s` (optional) is the travel speed, used
// only for the wheelbase delay of a vehicle with more than one axle.
double travel_speed(TableReader& r) {
  return r.number("speed_m_per_s", 0,
                  {.what = "Travel speed, only for the delay between the axles of a half car "
                           "(0: not given).",
                   .range = above(0),
                   .enforce = "must be > 0",
                   .shown_default = "(none)"});
}
// A spatial road's speed: the road is driven at it.
Doc driven_at() {
  return {.what = "Travel speed over the road.", .range = above(0)};
}
Doc start_m() {
  return {.what = "Where it starts along the road (the wheel is at 0 at t = 0)."};
}

RoadRead read_step(TableReader& r, Context) {
  road::Step p{r.number("height_m", -0.1, {.what = "Height of the step (negative: down)."}),
               r.number("start_s", 0, {.what = "When the step comes.", .range = at_least(0)})};
  return {p, "", travel_speed(r)};
}
RoadRead read_ramp(TableReader& r, Context) {
  road::Ramp p{
      r.number("height_m", -0.1, {.what = "Height reached at the ramp's end (negative: down)."}),
      r.number("start_s", 0, {.what = "When the ramp starts.", .range = at_least(0)}),
      r.number("duration_s", 0.01, {.what = "How long the ramp rises.", .range = above(0)})};
  return {p, "", travel_speed(r)};
}
RoadRead read_sine(TableReader& r, Context) {
  road::Sine p{r.number("amplitude_m", 0.01, {.what = "Amplitude of the road's height."}),
               r.number("frequency_hz", 1, {.what = "Frequency in time.", .range = above(0)}),
               r.number("phase_rad", 0,
                        {.what = "Phase at t = 0: height = amplitude sin(2 pi f t + phase)."})};
  return {p, "", travel_speed(r)};
}
RoadRead read_bump(TableReader& r, Context) {
  road::Bump p{r.number("height_m", 0.1, {.what = "Height of the (1 - cos) bump."}),
               r.number("length_m", 1, {.what = "Length of the bump.", .range = above(0)}),
               r.number("start_m", 1, start_m()), r.number("speed_m_per_s", 10, driven_at())};
  return {p, "", p.speed_m_per_s};
}
RoadRead read_pothole(TableReader& r, Context) {
  road::Pothole p{r.number("depth_m", 0.05, {.what = "Depth of the pothole.", .range = above(0)}),
                  r.number("length_m", 0.5, {.what = "Length of the pothole.", .range = above(0)}),
                  r.number("edge_m", 0.05,
                           {.what = "Length of each sloped edge.",
                            .range = noted(above(0), "at most length_m / 2")}),
                  r.number("start_m", 1, start_m()), r.number("speed_m_per_s", 10, driven_at())};
  return {p, "", p.speed_m_per_s};
}
RoadRead read_speed_bump(TableReader& r, Context) {
  road::SpeedBump p{
      r.number("height_m", 0.08, {.what = "Height of the plateau."}),
      r.number("length_m", 3.0,
               {.what = "Length of the speed bump, ramps included.", .range = above(0)}),
      r.number("ramp_m", 1.0,
               {.what = "Length of each ramp.", .range = noted(above(0), "at most length_m / 2")}),
      r.number("start_m", 1, start_m()), r.number("speed_m_per_s", 5, driven_at())};
  return {p, "", p.speed_m_per_s};
}

// A profile that starts after the run or ends before it would hold its first or last height (or
// repeat): refused, at `key`; a CSV file's message names the row at fault ("road.csv:2: ...").
void check_covers(TableReader& r, const road::Profile& p, double duration_s, const std::string& key,
                  const std::string& file = "") {
  if (r.describing()) return;
  try {
    road::check_covers(p, duration_s);
  } catch (const road::CoverageError& e) {
    std::string msg = e.message();
    if (const auto* t = std::get_if<road::Table>(&p); t && !file.empty()) {
      const bool start = e.at_start();
      const std::size_t line = start ? t->first_line : t->last_line;
      msg = file + (line ? ":" + std::to_string(line) : std::string()) + ": " +
            (start ? "its first row: " : "its last row: ") + msg;
    }
    r.fail(e.field(), msg);
  } catch (const std::invalid_argument& e) {
    r.fail(key, e.what());
  }
}

// x_m profiles are driven at speed_m_per_s (default 10); for t_s profiles it is optional.
RoadRead read_csv(TableReader& r, Context c) {
  const std::string file =
      (c.base /
       r.required_string("file", {.what = "The profile: a CSV of x_m,height_m (a road in space) or "
                                          "t_s,height_m (in time), relative to the scenario."}))
          .string();
  const bool given = r.has("speed_m_per_s");
  const double speed = r.number(
      "speed_m_per_s", 10,
      {.what = "Travel speed: an x_m profile is driven at it; for a t_s profile it is optional "
               "(the delay between a half car's axles).",
       .range = above(0)});
  RoadRead out;
  out.file = file;
  if (r.describing()) return out;
  try {
    out.profile = road::read_table_csv(file, speed);
  } catch (const std::runtime_error& e) {
    r.fail("file", e.what());
  }
  const auto& t = std::get<road::Table>(out.profile);
  if (t.spatial) {
    out.speed_m_per_s = t.speed_m_per_s;
  } else {
    if (given && !(speed > 0 && std::isfinite(speed)))
      r.fail("speed_m_per_s", "must be > 0, got " + shown_number(speed));
    out.speed_m_per_s = given ? speed : 0;
  }
  r.check([&] { road::validate(out.profile); }, "kind");
  check_covers(r, out.profile, c.duration_s, "file", file);
  return out;
}

// The reader checks each key itself first, with the reader's own wording and the value given;
// Iso8608Spec::validate (road/iso8608.cpp, a FieldError naming its key) stays the last word.
void check_iso8608(TableReader& r, const road::Iso8608Spec& s) {
  const auto need = [&](bool ok, const char* key, const std::string& msg, double got) {
    if (!ok) r.fail(key, msg + ", got " + shown_number(got));
  };
  need(std::isfinite(s.n_min) && s.n_min > 0, "n_min", "must be > 0 cycle/m", s.n_min);
  need(std::isfinite(s.n_max) && s.n_max > s.n_min, "n_max",
       "must be > n_min = " + shown_number(s.n_min) + " cycle/m", s.n_max);
  need(std::isfinite(s.step_m) && s.step_m > 0 && s.step_m < 0.5 / s.n_max, "step_m",
       "must be > 0 and below 1 / (2 n_max) = " + shown_number(0.5 / s.n_max) +
           " m, to resolve the shortest wavelength",
       s.step_m);
  need(std::isfinite(s.length_m) && s.length_m > 0 && s.length_m <= 1e6, "length_m",
       "must be > 0 and at most 1000 km", s.length_m);
  need(s.length_m * s.n_min >= 1, "length_m",
       "must be at least 1 / n_min = " + shown_number(1 / s.n_min) +
           " m, so that the longest wavelength fits",
       s.length_m);
  need(s.length_m / s.step_m <= 1 << 26, r.has("length_m") ? "length_m" : "step_m",
       "length_m / step_m must be at most 2^26 grid points", s.length_m / s.step_m);
}

RoadRead read_iso8608(TableReader& r, Context c) {
  road::Iso8608Spec spec;
  const std::string cls =
      r.string("class", "C",
               {.what = "ISO 8608 road class, from A (very good) to H (very poor).",
                .choices = {"A", "B", "C", "D", "E", "F", "G", "H"}});
  if (cls.size() != 1 || cls[0] < 'A' || cls[0] > 'H')
    r.fail("class", excerpt(cls) + " is not an ISO 8608 class; expected one of A ... H");
  spec.road_class = cls[0];
  r.node("speed_km_h");  // both are this kind's keys, whichever is given
  r.node("speed_m_per_s");
  if (r.has("speed_km_h") && r.has("speed_m_per_s"))
    r.fail("speed_m_per_s", "give speed_km_h or speed_m_per_s, not both");
  const double km_h =
      r.positive("speed_km_h", 72, {.what = "Travel speed (or speed_m_per_s, not both)."});
  const double m_per_s = r.positive(
      "speed_m_per_s", 20,
      {.what = "Travel speed (or speed_km_h, not both).", .shown_default = "20 (72 km/h)"});
  const double speed = r.has("speed_km_h") ? km_h / 3.6 : m_per_s;
  const double seed = r.number("seed", 1,
                               {.what = "Seed of the random phases: one seed, one road.",
                                .range = whole_within(0, 9007199254740992.0),
                                .enforce = "expected a non-negative whole number up to 2^53"});
  spec.seed = static_cast<std::uint64_t>(seed);
  spec.n_min = r.number(
      "n_min", spec.n_min,
      {.what = "Lowest spatial frequency of the profile.", .unit = "cycle/m", .range = above(0)});
  spec.n_max = r.number("n_max", spec.n_max,
                        {.what = "Highest spatial frequency of the profile.",
                         .unit = "cycle/m",
                         .range = noted("> n_min")});
  spec.step_m =
      r.number("step_m", spec.step_m,
               {.what = "Grid step of the generated profile.",
                .range = noted(above(0), "below 1 / (2 n_max); length_m / step_m <= 2^26")});
  // default: the distance driven, with a margin, and at least the longest wavelength
  spec.length_m = r.number("length_m", std::max(speed * c.duration_s + 10.0, 1.0 / spec.n_min),
                           {.what = "Length of road generated (it repeats after it).",
                            .range = noted(Range{0, 1e6, true}, "at least 1 / n_min"),
                            .shown_default = "(the distance driven + 10 m)"});
  check_iso8608(r, spec);
  RoadRead out;
  out.profile = r.check([&] {
    return road::Iso8608Road{speed, std::make_shared<const road::Iso8608Profile>(spec)};
  });
  out.speed_m_per_s = speed;
  r.check([&] { road::validate(out.profile); }, "kind", {{"speed_m_per_s", "speed_km_h"}});
  check_covers(r, out.profile, c.duration_s, "length_m");
  return out;
}

using Reader = RoadRead (*)(TableReader&, Context);

// One reader per road::Profile alternative, by its type: a new alternative without a reader
// does not compile.
template <class T>
constexpr Reader reader_of();
template <>
constexpr Reader reader_of<road::Step>() {
  return read_step;
}
template <>
constexpr Reader reader_of<road::Ramp>() {
  return read_ramp;
}
template <>
constexpr Reader reader_of<road::Bump>() {
  return read_bump;
}
template <>
constexpr Reader reader_of<road::Pothole>() {
  return read_pothole;
}
template <>
constexpr Reader reader_of<road::Sine>() {
  return read_sine;
}
template <>
constexpr Reader reader_of<road::Table>() {
  return read_csv;
}
template <>
constexpr Reader reader_of<road::SpeedBump>() {
  return read_speed_bump;
}
template <>
constexpr Reader reader_of<road::Iso8608Road>() {
  return read_iso8608;
}

template <std::size_t... I>
constexpr std::array<Reader, sizeof...(I)> readers(std::index_sequence<I...>) {
  return {reader_of<std::variant_alternative_t<I, road::Profile>>()...};
}
// In road::Profile's order, as road::profile_kinds() names them.
constexpr auto kReaders = readers(std::make_index_sequence<std::variant_size_v<road::Profile>>{});

}  // namespace

RoadRead read_road(TableReader& r, const RoadContext& c) {
  const std::vector<std::string>& names = road::profile_kinds();
  const std::string kind = r.string(
      "kind", "step",
      {.what =
           "The road profile. Its highest frequency as driven (a sine's frequency, n_max x speed, "
           "speed / length of a bump, speed / (2 edge) of a pothole's edges or a speed "
           "bump's ramps, 1 / (2 duration) of a ramp, the Nyquist frequency of a csv's "
           "rows) must be resolved: fewer than 3 RK4 steps (or exact-solver controller "
           "periods) per period is refused at the road's key, fewer than 6, or content "
           "above half the controller rate, is a warning (a csv: refused when its rows are "
           "closer than half a step, a warning closer than a step; docs/metrics.md).",
       .choices = names});
  const auto it = std::find(names.begin(), names.end(), kind);
  if (it == names.end())
    r.fail("kind", excerpt(kind) + " is not a road kind; expected " + listed(names));
  RoadRead out = kReaders[static_cast<std::size_t>(it - names.begin())](r, c);
  r.check([&] { road::validate(out.profile); }, "kind");
  return out;
}

}  // namespace ridelab::scenario::detail
