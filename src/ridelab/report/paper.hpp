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

/// Every published cell for the systems passive, fuzzy and pid found in the study.
std::vector<ComparisonRow> compare_with_paper(const StudyResult& r);

}  // namespace ridelab::report
