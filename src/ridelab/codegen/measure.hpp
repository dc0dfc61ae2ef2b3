#pragma once
// The generated code measured against the engine: its error per output on the check inputs,
// the bound the header states, the operation count.
#include <cstddef>
#include <string>
#include <vector>

#include "ridelab/codegen/compiled_model.hpp"
#include "ridelab/codegen/options.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::codegen {

struct OutputAccuracy {
  std::string name;
  double max_abs = 0;            ///< max |generated - engine|, in the output's units
  double max_rel = 0;            ///< the same, over the output's range
  double bound_rel = 0;          ///< the bound stated in the header, over the range
  std::size_t identical = 0;     ///< check inputs where the two agree bit for bit (as doubles)
  std::size_t nan_mismatch = 0;  ///< check inputs where exactly one side was NaN (left out)
  std::size_t nan_both = 0;      ///< check inputs where the engine (and the code) gave NaN
};

struct Accuracy {
  std::size_t random_inputs = 0, knot_inputs = 0, grid_inputs = 0;
  std::vector<OutputAccuracy> outputs;
  unsigned long worst_ops = 0;  ///< arithmetic operations, the most over the check inputs
  std::size_t checked() const noexcept { return random_inputs + knot_inputs + grid_inputs; }
};

/// Runs the compiled model on the check inputs (10^4 random, every knot, and for a table a grid
/// four times as dense as its own) against the engine with the same options.
Accuracy measure(const fuzzy::Fis& fis, const CodegenOptions& options, const CompiledModel& cm);

}  // namespace ridelab::codegen
