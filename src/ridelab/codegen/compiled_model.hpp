#pragma once
// What the generated code computes, callable from C++ (tests, the fuzzy_c controller, and
// generate(), which measures it against the engine before writing it).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ridelab/codegen/options.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::codegen {

struct Generated;

/// The generated model, held in memory and evaluated by ridelab's own compilation of the
/// kernel: the same arithmetic as the written PREFIX.c, on the host. It owns its scratch, so
/// one thread at a time (one per controller).
class CompiledModel {
 public:
  CompiledModel(const fuzzy::Fis& fis, const CodegenOptions& options, std::string_view source);
  ~CompiledModel();
  CompiledModel(CompiledModel&&) noexcept;
  CompiledModel& operator=(CompiledModel&&) noexcept;

  Scalar scalar() const noexcept;
  std::size_t num_inputs() const noexcept;
  std::size_t num_outputs() const noexcept;
  /// Physical inputs in, physical outputs out. Fixed point quantises the inputs to their codes
  /// (the nearest) and returns the outputs' codes in physical units. Returns the C status.
  int evaluate(const double* in, double* out) const;
  /// Fixed point: the code of x on input i, and the physical value of a code (output j).
  std::int64_t input_code(std::size_t i, double x) const;
  double input_value(std::size_t i, std::int64_t code) const;
  double output_value(std::size_t j, std::int64_t code) const;
  /// The operations the last evaluate() counted.
  unsigned long last_ops() const noexcept;
  /// Evaluates raw codes (fixed point) or values (floating point) as the C function does.
  int evaluate_raw(const void* in, void* out) const;

  struct Impl;

 private:
  friend Generated generate(const fuzzy::Fis&, const CodegenOptions&, std::string_view);
  Impl* impl_;
};

}  // namespace ridelab::codegen
