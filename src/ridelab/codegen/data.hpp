#pragma once
// Internal to codegen/: what its pieces share. The FIS as the tables of the C model (`Data`,
// built once by build(), data.cpp), which the emitter writes (codegen.cpp) and CompiledModel
// types for one scalar (compiled_model.cpp); the codes of fixed point; the refusal of what
// codegen does not support.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/codegen/compiled_model.hpp"
#include "ridelab/codegen/options.hpp"
#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::codegen::detail {

inline bool is_fixed(Scalar s) noexcept {
  return s == Scalar::q15 || s == Scalar::q31;
}
inline int io_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 16 : 32;
}
inline int frac_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 15 : 30;
}
inline int sub_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 16 : 0;
}
inline double io_min(Scalar s) noexcept {
  return -std::ldexp(1.0, io_bits(s) - 1);
}
inline double io_max(Scalar s) noexcept {
  return std::ldexp(1.0, io_bits(s) - 1) - 1;
}

// The code of x on [lo, hi] (fractional): QMIN at lo, QMAX at hi.
inline double code_of(Scalar s, double lo, double hi, double x) {
  return io_min(s) + (x - lo) / (hi - lo) * (io_max(s) - io_min(s));
}
inline double value_of(Scalar s, double lo, double hi, double code) {
  return lo + (code - io_min(s)) * ((hi - lo) / (io_max(s) - io_min(s)));
}

inline int op_code(fuzzy::Op op) {
  return static_cast<int>(op);
}

// Everything the C model holds, before it is typed for one scalar.
struct Data {
  Scalar scalar = Scalar::double_;
  bool table_mode = false;
  int num_inputs = 0, num_outputs = 0, num_rules = 0, sugeno = 0;
  int and_op = 0, or_op = 0, imp_op = 0, agg_op = 0, defuzz = 0, exact = 0, points = 0;
  std::vector<int> term_begin, param_begin, slot_begin, knot_begin, slot_param, grid;
  std::vector<int> support_r, support_q;  // sampled: per slot its nonzero points [i0, i1)
  std::vector<int> slot_term;             // per slot: its output term
  std::vector<unsigned char> term_shape, ante_not, ante_hedge, rule_or, slot_not, slot_hedge,
      slot_linear;
  std::vector<short> ante_term, cons_slot;
  std::vector<short> ante_power, hedge_key;  // fixed point: hedges as curves
  std::vector<std::int64_t> hedge_curve_q;
  int hedge_points = 0;
  // floating point
  std::vector<double> in_min, in_max, params, weight_r, out_min, out_max, out_mid_r, table_r, xs_r,
      knot_x, knot_y, sparams_r, grid_r;
  // fixed point
  std::vector<int> term_curve;  // fixed point: smooth terms as curves
  std::vector<std::int64_t> curve_q;
  int curve_points = 0;
  std::vector<std::int64_t> trap, weight_q, out_mid_q, table_q, xs_q, sparams_q, grid_q;
  std::vector<unsigned> xs_abs_rank;
  // the kernel's switches
  bool use_curve = false, use_power_curve = false;
  bool use_smooth = false, use_pow = false, use_sqrt = false, use_sampled = false,
       use_exact = false, use_sugeno = false, use_bisector = false, use_maxima = false;
  // scratch sizes
  std::size_t num_terms = 0, max_sets = 1, max_breaks = 2, max_slots = 1;
};

/// The model's tables for `opt`: FisError (file = `source`) for what codegen does not support.
Data build(const fuzzy::Fis& fis, const CodegenOptions& opt, std::string_view source);

/// Throws fuzzy::FisError("codegen: " + what, source).
[[noreturn]] void unsupported(const std::string& what, std::string_view source);
/// A number in a message: "%.3g".
std::string number(double v);
/// A setting with its value as the caller spells it (CodegenOptions::spelling): "--scalar q15"
/// on the command line, "scalar q15" with the library's own names.
std::string setting(const Spelling& spelling, const std::string& name, const std::string& value);
/// setting(spelling, "scalar", NAME).
std::string scalar_flag(Scalar s, const Spelling& spelling);

}  // namespace ridelab::codegen::detail

namespace ridelab::codegen {

/// The compiled model's state: its Data (which generate() writes) and the model typed for one
/// scalar, evaluated by ridelab's compilation of the kernel (compiled_model.cpp).
struct CompiledModel::Impl {
  detail::Data data;
  struct Buffers {  // evaluate(): the inputs and outputs in the C function's types
    std::vector<float> f_in, f_out;
    std::vector<std::int16_t> q15_in, q15_out;
    std::vector<std::int32_t> q31_in, q31_out;
  } buffers;
  std::vector<std::shared_ptr<void>> pool;
  std::shared_ptr<void> model;
  std::shared_ptr<void> scratch;
  int (*eval)(const void*, const void*, void*, void*) = nullptr;
  unsigned long* ops = nullptr;

  template <class T, class S>
  const T* keep(const std::vector<S>& v);
  template <class T>
  T* scratch_array(std::size_t n);
  template <class M>
  void fill_common(M& m);
  template <class K>
  void make_floating();
  template <class K>
  void make_fixed();
};

}  // namespace ridelab::codegen
