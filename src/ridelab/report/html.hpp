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

namespace detail {
/// How the report inlines gnuplot's SVG at about half its size, drawn the same at the figure's
/// pixels: a path of absolute moves and lines ("M80.00,181.43 L80.96,193.25 ...") as relative
/// lines between points rounded to a tenth of a pixel ("M80,181.4l1,11.9 ..."), at most four
/// points a pixel column (the first, the lowest and the highest in their order, the last: the
/// min/max envelope) and no point inside a straight run; anything else is returned as it is. A
/// surface cell <polygon fill = 'rgb(r, g, b)' points = '...'/> as <path fill='#rrggbb'
/// d='...z'/> ("" when the element is not one).
std::string compact_path(const std::string& d);
std::string compact_polygon(const std::string& element);
}  // namespace detail

}  // namespace ridelab::report
