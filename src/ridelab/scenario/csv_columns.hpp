#pragma once
// Reads named numeric columns of a CSV file with a header row (recorded traces, accelerometer
// logs). Errors name the file and line.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"

namespace ridelab::scenario {

/// The longest line the CSV readers take: a binary file or /dev/zero is an error, not a
/// machine out of memory.
inline constexpr std::size_t kMaxCsvLineBytes = 65536;

using ridelab::LineStatus;
/// ridelab::read_text_line (text.hpp) with the CSV readers' bound.
inline LineStatus read_text_line(std::istream& in, std::string& line,
                                 std::size_t max_bytes = kMaxCsvLineBytes) {
  return ridelab::read_text_line(in, line, max_bytes);
}

/// Named columns of a CSV file and the line each row came from.
struct CsvColumns {
  std::vector<std::vector<double>> values;  ///< one vector per requested name, in that order
  std::vector<std::size_t> lines;           ///< the file's line number of each row (from 1)
  std::vector<std::string> header;          ///< every column's name, in the file's order
};

/// The columns `names` of a CSV file: a header row (a UTF-8 byte-order mark before it is
/// allowed; blank lines and lines starting with '#' are skipped anywhere), then rows with as
/// many fields as the header (fields may be "quoted"). Throws ScenarioError naming the file and
/// line: unreadable file or a directory, no header, a missing or twice-named column (the message
/// lists the header), a row with more or fewer fields than the header, a field of a requested
/// column that is not a finite number, a line longer than kMaxCsvLineBytes, an unclosed quote.
/// Other columns are not read as numbers (`header` names them all). Quoted content is shown
/// through excerpt() (text.hpp).
CsvColumns read_columns(const std::string& path, const std::vector<std::string>& names);
/// The same from a stream; `source` names it in messages.
CsvColumns read_columns(std::istream& in, const std::string& source,
                        const std::vector<std::string>& names);

/// read_columns(path, names).values.
std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                  const std::vector<std::string>& names);

}  // namespace ridelab::scenario
