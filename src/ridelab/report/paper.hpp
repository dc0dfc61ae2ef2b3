#pragma once
// The paper's published numbers (Tables 2 and 3, and the widths of the Discussion), transcribed
// exactly, and the comparison of ridelab's numbers with them, each difference explained.
#include <optional>
#include <string>
#include <vector>

#include "ridelab/report/study.hpp"

namespace ridelab::report {

struct ComparisonRow {
  std::string system, signal, stat;  // stat: max, min, width, reduction_percent
  double paper;
  double ridelab;
  double difference_percent;  // 100 (ridelab - paper) / |paper|
  std::string note;           // why they differ (empty when within 2 %)
};

/// One published cell: `system` passive, fuzzy or pid; `signal` 0 deflection, 1 velocity, 2
/// acceleration; `stat` max, min, width or reduction_percent (fuzzy and pid). nullopt when the
/// paper has no such cell. Transcribed as printed (the PID velocity minimum's -0.498 included).
std::optional<double> published_value(const std::string& system, int signal,
                                      const std::string& stat);

/// Every published cell for the systems passive, fuzzy and pid found in the study.
std::vector<ComparisonRow> compare_with_paper(const StudyResult& r);

}  // namespace ridelab::report
