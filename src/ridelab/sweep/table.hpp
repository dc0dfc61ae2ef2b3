#pragma once
// Internal to sweep/: the sweep table's CSV (table.cpp), written by the pool's sink and by
// write_csv, read back by resume (resume.cpp) and the summary (summary.cpp).
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "ridelab/sweep/sweep.hpp"

namespace ridelab::sweep::detail {

/// Appends the rows of one case: case, its values, controller, status, the metrics (n_metrics
/// columns, empty where a row has none), each record with its "\n".
void append_rows(std::string& out, const std::vector<std::string>& values,
                 const std::vector<Row>& rows, std::size_t n_metrics);
/// CSV records, each with its "\n"; a quoted field may hold line breaks. `whole` (if given) is
/// false for a record cut short: the file ends inside it, before its line break.
bool next_record(std::istream& in, std::string& rec, bool* whole = nullptr);
/// The fields of a record, unquoted (the record ends at its unquoted line break).
std::vector<std::string> fields(const std::string& rec);
/// Field `k` of a record, unquoted ("" when it has fewer).
std::string field(const std::string& rec, std::size_t k);
/// The case number of a record, or npos when it does not start with one.
std::size_t case_of(const std::string& rec);

}  // namespace ridelab::sweep::detail
