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
  const std::size_t n = fis.inputs().size();
  if (fis.outputs().size() != 1)
    throw FieldError("fis", "the FIS has " + std::to_string(fis.outputs().size()) +
                                " outputs; a force controller needs exactly 1 (the force)");
  if (fis.rules().empty())
    throw FieldError("fis",
                     "the FIS has no rules: it would give the midpoint of its output range at "
                     "every sample");
  if (map.inputs.size() != n)
    throw FieldError("inputs", "the FIS has " + std::to_string(n) + " inputs but " +
                                   std::to_string(map.inputs.size()) + " signals are mapped");
  if (map.input_scale.size() != n)
    throw FieldError("input_scale", "needs " + std::to_string(n) +
                                        " values (one per FIS input), got " +
                                        std::to_string(map.input_scale.size()));
  for (double s : map.input_scale)
    if (!std::isfinite(s))
      throw FieldError("input_scale", "values must be finite numbers, got " + shown_number(s));
  if (!std::isfinite(map.output_scale))
    throw FieldError("output_scale",
                     "must be a finite number, got " + shown_number(map.output_scale));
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
  const bool fixed = code.scalar == codegen::Scalar::q15 || code.scalar == codegen::Scalar::q31;
  if (fixed && code.table.empty() && fis.type() == fuzzy::FisType::mamdani &&
      code.centroid == fuzzy::DefuzzMode::sampled && code.points > codegen::kMaxFixedPoints)
    throw FieldError("points", "scalar " + std::string(codegen::to_string(code.scalar)) +
                                   " takes at most " + std::to_string(codegen::kMaxFixedPoints) +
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

double signal_of(const Measurement& m, Signal s) {
  switch (s) {
    case Signal::deflection:
      return m.deflection_m;
    case Signal::velocity:
      return m.velocity_m_per_s;
    case Signal::acceleration:
      return m.acceleration_m_per_s2;
    case Signal::body_velocity:
      return m.body_velocity_m_per_s;
    case Signal::body_acceleration:
      return m.body_acceleration_m_per_s2;
  }
  return 0;
}

}  // namespace

FuzzyC::FuzzyC(const fuzzy::Fis& fis, const codegen::CodegenOptions& code, FuzzyMapping mapping,
               std::string_view source)
    : model_(compile(fis, code, mapping, source)),
      map_(std::move(mapping)),
      in_(model_.num_inputs()) {}

double FuzzyC::force_N(const Measurement& m, double) {
  for (std::size_t i = 0; i < in_.size(); ++i) {
    in_[i] = map_.input_scale[i] * signal_of(m, map_.inputs[i]);
    // the engine's answer to a NaN or infinite input; fixed point would quantise it to a code
    if (!std::isfinite(in_[i])) return std::numeric_limits<double>::quiet_NaN();
  }
  double out = 0;
  if (model_.evaluate(in_.data(), &out) == 1) ++unfired_;
  return map_.output_scale * out;
}

}  // namespace ridelab::control
