#pragma once
// Dependency-free C99 code for a FIS (`ridelab fis codegen`): PREFIX.h and PREFIX.c, in double,
// float, or integer-only Q15/Q31 fixed point, either the inference itself (kernel.h with the
// FIS's constant tables) or a lookup table on a grid with multilinear interpolation.
//
//   CodegenOptions opt;  opt.scalar = Scalar::q15;
//   Generated g = generate(read_fis_file("data/paper.fis"), opt, "data/paper.fis");
//   // g.header, g.source: the files; g.accuracy: measured against the engine
//
// Before it returns, generate() runs the very code it writes (the kernel is compiled into
// ridelab for each scalar type) on check inputs, against the engine, and writes the measured
// error, the stated bound and the operation count into the header comment.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::codegen {

enum class Scalar { double_, float_, q15, q31 };
std::string_view to_string(Scalar s) noexcept;
/// "double", "float", "q15", "q31"; throws fuzzy::FisError naming the valid ones.
Scalar scalar_from_string(std::string_view s);

struct CodegenOptions {
  std::string name;  ///< C prefix; empty = the FIS name, made a valid C identifier
  fuzzy::DefuzzMode centroid = fuzzy::DefuzzMode::sampled;
  std::size_t points = 101;  ///< sample points of --centroid sampled
  Scalar scalar = Scalar::double_;
  std::vector<std::size_t> table;  ///< grid points per input; empty = the inference itself
};

/// Caps: a table larger than this is refused (estimated size in the message).
inline constexpr std::size_t kMaxTableBytes = std::size_t{16} << 20;
inline constexpr std::size_t kMaxTableInputs = 16;
/// The longest --name: PREFIX_evaluate keeps within C99's 31 significant characters of an
/// external identifier.
inline constexpr std::size_t kMaxPrefix = 22;
/// Sample points at most (fixed point: the moment sums stay within 64 bits; every scalar: the
/// tables hold every point of every consequent set).
inline constexpr std::size_t kMaxCodegenPoints = 65536;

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

struct Generated {
  std::string prefix;
  std::string header, source;  ///< PREFIX.h and PREFIX.c
  Accuracy accuracy;
  std::size_t table_bytes = 0;  ///< the constant tables (the model, or the lookup table)
};

/// Generates the code and measures it. Throws fuzzy::FisError (file = `source`) for what
/// codegen does not support, a prefix that is not a C identifier, or a table over the caps.
Generated generate(const fuzzy::Fis& fis, const CodegenOptions& options, std::string_view source);

/// The FIS name made a C identifier: letters, digits and '_' kept, others '_', a leading digit
/// prefixed with '_'; "fis" when nothing is left.
std::string c_identifier(std::string_view name);
/// True when `s` is a valid C identifier that is not a C keyword.
bool is_c_identifier(std::string_view s) noexcept;

// ---- what the generated code computes, callable from C++ (tests, the fuzzy_c controller) ----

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

/// Runs the compiled model on the check inputs (10^4 random, every knot, and for a table a grid
/// four times as dense as its own) against the engine with the same options.
Accuracy measure(const fuzzy::Fis& fis, const CodegenOptions& options, const CompiledModel& cm);

}  // namespace ridelab::codegen
