#pragma once
// What `ridelab fis codegen` is asked for: the scalar type, the centroid, a lookup table, the
// prefix (CodegenOptions), and the caps it holds them to.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/spelling.hpp"

namespace ridelab::codegen {

enum class Scalar { double_, float_, q15, q31 };
std::string_view to_string(Scalar s) noexcept;
/// "double", "float", "q15", "q31"; throws fuzzy::FisError naming the valid ones (and the
/// setting as `spelling` spells "scalar").
Scalar scalar_from_string(std::string_view s, const Spelling& spelling = {});

struct CodegenOptions {
  std::string name;  ///< C prefix; empty = the FIS name, made a valid C identifier
  fuzzy::DefuzzMode centroid = fuzzy::DefuzzMode::sampled;
  std::size_t points = 101;  ///< sample points of a sampled centroid
  Scalar scalar = Scalar::double_;
  std::vector<std::size_t> table;  ///< grid points per input; empty = the inference itself
  /// How the messages name these settings ("scalar" -> "--scalar" on the command line);
  /// empty: their own names, which are also the scenario keys of kind = "fuzzy_c"
  Spelling spelling;
};

/// Caps: a table larger than this is refused (estimated size in the message).
inline constexpr std::size_t kMaxTableBytes = std::size_t{16} << 20;
inline constexpr std::size_t kMaxTableInputs = 16;
/// The longest name (prefix): PREFIX_evaluate keeps within C99's 31 significant characters of an
/// external identifier.
inline constexpr std::size_t kMaxPrefix = 22;
/// Sample points at most (fixed point: the moment sums stay within 64 bits; every scalar: the
/// tables hold every point of every consequent set).
inline constexpr std::size_t kMaxCodegenPoints = 65536;

}  // namespace ridelab::codegen
