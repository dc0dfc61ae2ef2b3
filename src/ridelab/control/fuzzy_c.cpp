#include "ridelab/control/fuzzy_c.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/error.hpp"

namespace ridelab::control {
namespace {

// Fuzzy's contract, and what the generated code needs of its options before it is generated.
void validate(const fuzzy::Fis& fis, const codegen::CodegenOptions& code, const FuzzyMapping& map) {
  validate_fuzzy_mapping(fis, map);
  const std::size_t n = fis.inputs().size();
  if (!code.table.empty()) {
    if (code.table.size() != n)
      throw FieldError("table", "needs one grid size per FIS input (" + std::to_string(n) +
                                    "), got " + std::to_string(code.table.size()));
    for (std::size_t i = 0; i < n; ++i)
      if (code.table[i] < 2)
        throw FieldError("table", "input '" + fis.inputs()[i].name +
                                      "' needs at least 2 grid points, got " +
                                      std::to_string(code.table[i]));
  }
  if (code.table.empty() && fis.type() == fuzzy::FisType::mamdani &&
      code.centroid == fuzzy::DefuzzMode::sampled && code.points > codegen::kMaxCodegenPoints)
    throw FieldError("points", "scalar " + std::string(codegen::to_string(code.scalar)) +
                                   " takes at most " + std::to_string(codegen::kMaxCodegenPoints) +
                                   " points, got " + std::to_string(code.points));
}

codegen::CompiledModel compile(const fuzzy::Fis& fis, const codegen::CodegenOptions& code,
                               const FuzzyMapping& map, std::string_view source) {
  validate(fis, code, map);
  try {
    return codegen::CompiledModel(fis, code, source);
  } catch (const fuzzy::FisError& e) {
    // the option that chose the variant the generator refuses
    const char* field = !code.table.empty()                         ? "table"
                        : code.centroid == fuzzy::DefuzzMode::exact ? "centroid"
                                                                    : "scalar";
    throw FieldError(field, e.what());
  }
}

}  // namespace

FuzzyC::FuzzyC(const fuzzy::Fis& fis, const codegen::CodegenOptions& code, FuzzyMapping mapping,
               std::string_view source)
    : model_(compile(fis, code, mapping, source)),
      map_(std::move(mapping)),
      in_(model_.num_inputs()) {}

double FuzzyC::force_N(const Measurement& m, double dt_s) {
  reader_.read(m, dt_s, in_);
  // the engine's answer to a NaN or infinite input; fixed point would quantise it to a code
  for (double v : in_)
    if (!std::isfinite(v)) return std::numeric_limits<double>::quiet_NaN();
  double out = 0;
  if (model_.evaluate(in_.data(), &out) == 1) ++unfired_;
  return map_.output_scale * out;
}

}  // namespace ridelab::control
