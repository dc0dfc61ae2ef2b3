#pragma once
// A self-contained HTML report (no network; figures inline as SVG): the scenario, Tables 2 and 3
// with ridelab beside the paper and the differences highlighted, the figures, the assumptions.
#include <string>
#include <vector>

#include "ridelab/report/figures.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"

namespace ridelab::report {

/// `figure_dir` holds the figures' NAME.svg files.
std::string report_html(const StudyResult& r, const std::vector<ComparisonRow>* paper,
                        const std::vector<Figure>& figures, const std::string& figure_dir);

}  // namespace ridelab::report
