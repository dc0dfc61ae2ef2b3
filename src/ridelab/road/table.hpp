#pragma once
// The road kind "csv": a table of heights read from a CSV file (read_table_csv), its validate()
// and its road at time t (at(), inline for evaluate_many()'s loop).
#include <algorithm>
#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road {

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

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Table& r);

/// The road under the tyre at time t. `r` holds at least two rows (validate).
inline model::RoadInput at(const Table& r, double t) noexcept {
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

}  // namespace ridelab::road
