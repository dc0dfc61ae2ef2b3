#pragma once
// Text for a terminal of 100 columns: prose wrapped at spaces, tables of one column per system
// split into blocks of columns that fit, each block with the row labels again.
#include <cstddef>
#include <string>
#include <vector>

namespace ridelab::report {

inline constexpr std::size_t kTerminalColumns = 100;

/// Every line of `text` longer than `width` broken at spaces, the continuation indented four
/// spaces deeper than the line; a word longer than the width is left whole.
std::string wrap_lines(const std::string& text, std::size_t width = kTerminalColumns);

/// A table with a label column and one column per `headers` entry (rows[i].second[j] under
/// headers[j]), right-aligned, two spaces of indent. When all columns do not fit in `width`,
/// the table is printed in blocks of as many columns as fit, each block headed "(columns a-b of
/// n)" and carrying the labels again.
std::string column_blocks(const std::string& label_header, const std::vector<std::string>& headers,
                          const std::vector<std::pair<std::string, std::vector<std::string>>>& rows,
                          std::size_t width = kTerminalColumns);

}  // namespace ridelab::report
