#pragma once
// Result files of a study, written into a temporary folder beside DIR and renamed into place
// at the end, so that a failed run never leaves half a result:
//   table2.csv             system,signal,max,min,width
//   table3.csv             system,signal,reduction_percent (against the baseline)
//   paper_comparison.csv   system,signal,stat,paper,ridelab,difference_percent,note (paper only)
//   traces/<system>.csv    one row per controller sample
//   metrics.json           the same numbers, machine-readable
#include <string>
#include <vector>

#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"

namespace ridelab::report {

/// Throws std::runtime_error on I/O failure (DIR is then left as it was).
void write_results(const StudyResult& r, const std::vector<ComparisonRow>* paper,
                   const std::string& dir);

/// Tables 2 and 3 (and the comparison, when given) as text for the terminal.
std::string summary_text(const StudyResult& r, const std::vector<ComparisonRow>* paper);

}  // namespace ridelab::report
