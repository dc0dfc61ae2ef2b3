#pragma once
// Road profiles: the height W under the tyre and its rate dW/dt at time t. Spatial profiles
// (bump, pothole, CSV in x) are driven at a constant speed: x = v t, dW/dt = v dW/dx.
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/iso8608.hpp"

namespace ridelab::road {

/// The paper's input: W jumps to `height_m` at `start_s` and stays. It acts through the tyre
/// spring only: dW/dt = 0 (a Simulink Step fed through a Derivative block gives the same).
struct Step {
  double height_m = -0.1;
  double start_s = 0.0;
};
/// A step smoothed into a ramp of `duration_s` (true dW/dt = height / duration on the ramp).
struct Ramp {
  double height_m = -0.1;
  double start_s = 0.0;
  double duration_s = 0.01;
};
/// One half-cosine bump (negative height: a dip) of `length_m`, starting at `start_m`.
struct Bump {
  double height_m = 0.1;
  double length_m = 1.0;
  double start_m = 1.0;
  double speed_m_per_s = 10.0;
};
/// A pothole: a flat-bottomed dip of `depth_m` (> 0) and `length_m`, with half-cosine edges of
/// `edge_m` each.
struct Pothole {
  double depth_m = 0.05;
  double length_m = 0.5;
  double edge_m = 0.05;
  double start_m = 1.0;
  double speed_m_per_s = 10.0;
};
/// A speed bump (road hump): rises by `height_m` over `ramp_m` (half-cosine), stays up, and comes
/// down over `ramp_m`; `length_m` overall, starting at `start_m`.
struct SpeedBump {
  double height_m = 0.08;
  double length_m = 3.0;
  double ramp_m = 1.0;
  double start_m = 1.0;
  double speed_m_per_s = 5.0;
};
/// An ISO 8608 random road driven at a constant speed (see iso8608.hpp).
struct Iso8608Road {
  double speed_m_per_s = 20.0;
  std::shared_ptr<const Iso8608Profile> profile;
};
struct Sine {
  double amplitude_m = 0.01;
  double frequency_hz = 1.0;
  double phase_rad = 0.0;
};
/// A profile from a CSV file: columns (t_s or x_m, height_m), linear interpolation, the ends
/// held (a scenario's profile must cover its run: check_covers). With x, the profile is driven
/// at `speed_m_per_s`.
struct Table {
  bool spatial = false;
  double speed_m_per_s = 10.0;
  std::vector<double> abscissa;  // strictly increasing
  std::vector<double> height_m;
  /// The file's lines of the first and the last row (read_table_csv; 0: not from a file).
  std::size_t first_line = 0, last_line = 0;
};

using Profile = std::variant<Step, Ramp, Bump, Pothole, Sine, Table, SpeedBump, Iso8608Road>;

/// Throws std::invalid_argument naming the bad field.
void validate(const Profile& p);

model::RoadInput evaluate(const Profile& p, double t_s) noexcept;

/// A road profile file that cannot be read: the message names the file, the line (when there
/// is one), the column and what was expected. Derives from std::runtime_error.
class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a two-column CSV: a header `t_s,height_m` or `x_m,height_m` (blanks around the names
/// and a UTF-8 byte-order mark at the start are allowed), then one row of exactly two finite
/// numbers per line, the first strictly increasing; blank lines and lines starting with '#' are
/// skipped. At least two rows. Throws TableError naming the file and line: an unreadable file,
/// a directory or other non-regular file, a wrong header, a row with a missing or an extra
/// field, a field that is not a finite number, a height beyond kMaxTableHeight_m, a slope
/// between rows beyond the range of a double, a line longer than kMaxTableLineBytes.
Table read_table_csv(const std::string& path, double speed_m_per_s);
/// The same from a stream; `source` names it in messages.
Table read_table_csv(std::istream& in, const std::string& source, double speed_m_per_s);
inline constexpr std::size_t kMaxTableLineBytes = 65536;
/// The largest |height_m| a profile file may hold: 10 km, beyond any road.
inline constexpr double kMaxTableHeight_m = 1e4;

/// check_covers()'s refusal: the [road] key at fault ("file", "length_m"), what is wrong, and
/// which end of a table is short. what() is "road.KEY: MESSAGE".
class CoverageError : public std::invalid_argument {
 public:
  CoverageError(std::string field, std::string message, bool at_start)
      : std::invalid_argument("road." + field + ": " + message),
        field_(std::move(field)),
        message_(std::move(message)),
        at_start_(at_start) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& message() const noexcept { return message_; }
  /// The table starts after the run does (else it, or an ISO 8608 road, ends before it).
  bool at_start() const noexcept { return at_start_; }

 private:
  std::string field_, message_;
  bool at_start_ = false;
};

/// Throws CoverageError when a profile that ends does not cover a run of `duration_s`
/// from t = 0: a CSV table whose first row comes after t = 0 (x = 0) or whose last row comes
/// before the end of the run (the message starts "road.file: "), or an ISO 8608 road whose length_m
/// is shorter than speed x duration (it would repeat; "road.length_m: "). The message says where
/// the profile ends, when the run ends and what to change. Other kinds are defined everywhere. A
/// duration that is not a finite number >= 0 is an error too.
void check_covers(const Profile& p, double duration_s);

/// Every kind's name, in Profile's order ("step", "ramp", ..., "csv" for a Table, "iso8608"):
/// the names a scenario's [road] kind takes.
const std::vector<std::string>& profile_kinds();
/// The kind's name of `p` (from profile_kinds()).
std::string kind_name(const Profile& p);

}  // namespace ridelab::road
