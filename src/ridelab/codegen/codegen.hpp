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
//
// The pieces, one file pair each: options.hpp (Scalar, CodegenOptions, the caps),
// identifiers.hpp (the C prefix), compiled_model.hpp (what the written code computes, run in
// ridelab), measure.hpp (against the engine); generate() here writes the files (codegen.cpp).
#include <cstddef>
#include <string>
#include <string_view>

#include "ridelab/codegen/compiled_model.hpp"
#include "ridelab/codegen/identifiers.hpp"
#include "ridelab/codegen/measure.hpp"
#include "ridelab/codegen/options.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::codegen {

struct Generated {
  std::string prefix;
  std::string header, source;  ///< PREFIX.h and PREFIX.c
  Accuracy accuracy;
  std::size_t table_bytes = 0;  ///< the constant tables (the model, or the lookup table)
};

/// Generates the code and measures it. Throws fuzzy::FisError (file = `source`) for what
/// codegen does not support, a prefix that is not a C identifier, or a table over the caps.
Generated generate(const fuzzy::Fis& fis, const CodegenOptions& options, std::string_view source);

}  // namespace ridelab::codegen
