#pragma once
// The generated C code as the controller (kind = "fuzzy_c"): a FIS evaluated by the very code
// `ridelab fis codegen` writes (codegen::CompiledModel: ridelab's own compilation of the C
// kernel, the same arithmetic as PREFIX.c), in double, float, Q15 or Q31, as the inference itself
// or as a lookup table. It is control::Fuzzy with the engine replaced by the generated code:
// input i is scale[i] * signal[i], the force is output_scale * output 0 (the same FuzzyMapping).
//
// In fixed point the measurement is quantised to the nearest input code (clamped to the code
// range, as the FIS's input range clamps) and the force is the output code in newtons: what a
// microcontroller running PREFIX.c does when it converts its sensors to codes. With
// scalar = double, centroid = sampled and no table the force is the engine-driven Fuzzy's, bit
// for bit (the generated double code is bit-identical to the engine in sampled mode).
#include <cstddef>
#include <string_view>
#include <vector>

#include "ridelab/codegen/codegen.hpp"
#include "ridelab/control/controller.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::control {

class FuzzyC final : public Controller {
 public:
  /// `code`: the generated code's options (scalar, centroid, points, table; the name is not
  /// used); `source`: the .fis path, for messages. Throws FieldError naming the field: as Fuzzy
  /// "fis" (not exactly one output, no rules), "inputs", "input_scale", "output_scale"; "table"
  /// for a grid without one size >= 2 per FIS input; and where the code generator refuses the
  /// FIS with these options (a fuzzy::FisError from codegen: a feature fixed point does not
  /// evaluate, an exact centroid in fixed point, a table over the size cap), that refusal at the
  /// option that chose the variant: "table" when a table is asked for, else "centroid" with
  /// centroid exact, else "scalar".
  FuzzyC(const fuzzy::Fis& fis, const codegen::CodegenOptions& code, FuzzyMapping mapping,
         std::string_view source);
  void reset() override { reader_.reset(); }
  /// NaN when a scaled input is NaN or infinite (as Fuzzy), at every scalar: never a code.
  double force_N(const Measurement& m, double dt_s) override;
  /// Samples where no rule fired (the code answered the midpoint of its output range).
  std::size_t unfired_samples() const noexcept { return unfired_; }
  /// No engine: the generated code is what it evaluated, and the engine's surfaces are not the
  /// code's (fixed point, a table).
  Diagnostics diagnostics() const override { return {unfired_, nullptr}; }
  const codegen::CompiledModel& model() const noexcept { return model_; }

 private:
  codegen::CompiledModel model_;
  FuzzyMapping map_;
  InputReader reader_{map_};
  std::vector<double> in_;
  std::size_t unfired_ = 0;
};

}  // namespace ridelab::control
