#pragma once
// Reading and writing MATLAB .fis files (the Fuzzy Logic Toolbox text format, version 2.0),
// tolerant of what real files contain: spaces around '=' and ':', CRLF line ends, comment lines
// starting with '%' or '#', blank lines, sections and keys in any order, names with spaces,
// Octave's hedges in rule indices.
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::fuzzy {

/// Files larger than this are rejected before parsing.
inline constexpr std::size_t kMaxFisFileBytes = 64u << 20;

/// Parses .fis text. `source` names it in error messages. Throws FisError with the line; besides
/// what Fis checks, two inputs (or two outputs) with the same name, or two terms of a variable
/// with the same name, are errors (rules number them, but people and `fis show` name them). An
/// input and an output may share a name, as may terms of different variables. Quoted text from
/// the file is escaped (text.hpp's excerpt), numbers in messages are %.6g.
Fis parse_fis(std::string_view text, const std::string& source = "<fis>");

/// Reads and parses a .fis file. Throws FisError naming the file and line.
Fis read_fis_file(const std::string& path);

/// The .fis text of a FIS; parse_fis(write_fis(f)) == f when f's names are distinct as above
/// (a Fis built in code may repeat them; its text is then refused by parse_fis).
std::string write_fis(const Fis& fis);

/// Writes a .fis file atomically (a temporary file of its own name in the same folder, made
/// with O_EXCL, then renamed over `path`). An existing `path` that is not a regular file (a
/// directory, a symbolic link, a device) is refused with std::invalid_argument; I/O failures
/// are std::runtime_error naming `path`.
void write_fis_file(const Fis& fis, const std::string& path);

/// Splits `text` on whitespace and commas and parses each field as a number (a leading '+' is
/// allowed; "nan" and "inf" parse). Returns false at the first field that is not a number and
/// sets `bad` to it; `out` then holds the numbers before it.
bool split_numbers(std::string_view text, std::vector<double>& out, std::string_view& bad);

}  // namespace ridelab::fuzzy
