#pragma once
// The FIS viewer (`ridelab fis view`, and one per fuzzy controller in report.html): MATLAB's Rule
// Viewer and Surface Viewer in a self-contained page. Its numbers are computed in the browser by
// ridelab's own engine, compiled to WebAssembly by Debian's emscripten at build time
// (viewer/fis_wasm.cpp) and embedded in the page with the .fis text: no network, no second
// implementation. docs/fuzzy.md.
#include <string>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"

namespace ridelab::viewer {

/// The engine's WebAssembly was built (emscripten was found at configure time).
bool available() noexcept;
/// Why not, for a message ("" when available()).
std::string unavailable_reason();

struct View {
  std::string id;        ///< the page element's id: letters, digits, '-' and '_'
  std::string title;     ///< shown above it (the FIS's name when empty)
  std::string fis_text;  ///< the .fis text the engine loads
  fuzzy::EvalOptions options;
  std::vector<std::string> input_units, output_units;  ///< "" or none: no unit shown
  std::vector<double> start;  ///< the sliders' first point (empty: the middle of each range)
  std::string note;           ///< a line under the title
};

/// The viewers' markup and scripts, to put in a page's body: one <section class="fis-view"> per
/// view, then the engine, the views' data and view.js, each once. Throws std::logic_error when
/// !available().
std::string embed(const std::vector<View>& views);
/// The CSS the viewers need, for the page's <style>.
std::string style();
/// A whole page: <!doctype html>, `title`, the style and embed(views).
std::string page(const std::vector<View>& views, const std::string& title);

}  // namespace ridelab::viewer
