#pragma once
// gnuplot's SVG, compacted for inlining into a page (report.html): about half the bytes, drawn
// the same at the figure's pixels.
#include <filesystem>
#include <string>

namespace ridelab::report {

/// The <svg ...>...</svg> element of a gnuplot SVG file (without the XML prolog and doctype),
/// its curves' paths and surface cells compacted, its empty groups dropped and its most frequent
/// group styles as classes (kSvgGroupCss); "" when the file holds no <svg> element.
std::string inline_svg(const std::filesystem::path& svg_file);

/// The style sheet rules the classes of inline_svg's groups need (the page's <style> holds them).
extern const char* const kSvgGroupCss;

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
