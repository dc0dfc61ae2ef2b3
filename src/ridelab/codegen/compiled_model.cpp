#include "ridelab/codegen/compiled_model.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

#include "ridelab/codegen/data.hpp"

// The kernel's types, once per scalar type, each in its own namespace.
#define RL_DOUBLE 0
#define RL_FLOAT 1
#define RL_Q15 2
#define RL_Q31 3
namespace ridelab::codegen::k_double {
#define RL_KIND RL_DOUBLE
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_double
namespace ridelab::codegen::k_float {
#define RL_KIND RL_FLOAT
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_float
namespace ridelab::codegen::k_q15 {
#define RL_KIND RL_Q15
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_q15
namespace ridelab::codegen::k_q31 {
#define RL_KIND RL_Q31
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_q31

// ridelab's own compilations of the kernel (kernel_tu.c.in)
extern "C" {
int ridelab_cg_eval_double(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_float(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q15(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q31(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_double_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_float_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q15_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q31_table(const void* m, const void* in, void* out, void* s);
}

namespace ridelab::codegen {

using detail::Data;
using detail::io_max;
using detail::io_min;
using detail::is_fixed;
using fuzzy::Fis;

namespace {
struct KDouble {
  using rl_real = k_double::rl_real;
  using rl_model = k_double::rl_model;
  using rl_scratch = k_double::rl_scratch;
};
struct KFloat {
  using rl_real = k_float::rl_real;
  using rl_model = k_float::rl_model;
  using rl_scratch = k_float::rl_scratch;
};
struct KQ15 {
  using rl_io = k_q15::rl_io;
  using rl_deg = k_q15::rl_deg;
  using rl_wide = k_q15::rl_wide;
  using rl_model = k_q15::rl_model;
  using rl_scratch = k_q15::rl_scratch;
};
struct KQ31 {
  using rl_io = k_q31::rl_io;
  using rl_deg = k_q31::rl_deg;
  using rl_wide = k_q31::rl_wide;
  using rl_model = k_q31::rl_model;
  using rl_scratch = k_q31::rl_scratch;
};
}  // namespace

template <class T, class S>
const T* CompiledModel::Impl::keep(const std::vector<S>& v) {
  if (v.empty()) return nullptr;
  auto buf = std::make_shared<std::vector<T>>(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    (*buf)[i] = static_cast<T>(v[i]);
  pool.push_back(buf);
  return buf->data();
}
template <class T>
T* CompiledModel::Impl::scratch_array(std::size_t n) {
  auto buf = std::make_shared<std::vector<T>>(std::max<std::size_t>(n, 1));
  pool.push_back(buf);
  return buf->data();
}

template <class M>
void CompiledModel::Impl::fill_common(M& m) {
  const Data& d = data;
  m.num_inputs = d.num_inputs;
  m.num_outputs = d.num_outputs;
  m.num_rules = d.num_rules;
  m.sugeno = d.sugeno;
  m.and_op = d.and_op;
  m.or_op = d.or_op;
  m.imp_op = d.imp_op;
  m.agg_op = d.agg_op;
  m.defuzz = d.defuzz;
  m.exact = d.exact;
  m.points = d.points;
  m.term_begin = keep<int>(d.term_begin);
  m.ante_term = keep<short>(d.ante_term);
  m.ante_not = keep<unsigned char>(d.ante_not);
  m.ante_hedge = keep<unsigned char>(d.ante_hedge);
  m.rule_or = keep<unsigned char>(d.rule_or);
  m.cons_slot = keep<short>(d.cons_slot);
  m.slot_begin = keep<int>(d.slot_begin);
  m.slot_not = keep<unsigned char>(d.slot_not);
  m.slot_hedge = keep<unsigned char>(d.slot_hedge);
  m.slot_linear = keep<unsigned char>(d.slot_linear);
  m.slot_param = keep<int>(d.slot_param);
  m.grid = keep<int>(d.grid);
}

template <class K>
void CompiledModel::Impl::make_floating() {
  using real = typename K::rl_real;
  auto m = std::make_shared<typename K::rl_model>();
  fill_common(*m);
  const Data& d = data;
  m->in_min = keep<real>(d.in_min);
  m->in_max = keep<real>(d.in_max);
  m->term_shape = keep<unsigned char>(d.term_shape);
  m->param_begin = keep<int>(d.param_begin);
  m->params = keep<real>(d.params);
  m->weight = keep<real>(d.weight_r);
  m->out_mid = keep<real>(d.out_mid_r);
  m->out_min = keep<real>(d.out_min);
  m->out_max = keep<real>(d.out_max);
  m->table = keep<real>(d.table_r);
  m->support = keep<int>(d.support_r);
  m->xs = keep<real>(d.xs_r);
  m->knot_begin = keep<int>(d.knot_begin);
  m->knot_x = keep<real>(d.knot_x);
  m->knot_y = keep<real>(d.knot_y);
  m->sparams = keep<real>(d.sparams_r);
  m->grid_values = keep<real>(d.grid_r);
  auto s = std::make_shared<typename K::rl_scratch>();
  s->mu = scratch_array<real>(d.num_terms);
  s->w = scratch_array<real>(static_cast<std::size_t>(d.num_rules));
  s->agg = scratch_array<real>(static_cast<std::size_t>(d.points));
  s->slot_w = scratch_array<real>(d.max_slots);
  s->fired = scratch_array<int>(static_cast<std::size_t>(d.num_rules));
  s->brk = scratch_array<real>(d.max_breaks);
  s->set_w = scratch_array<real>(d.max_sets);
  s->set_slot = scratch_array<int>(d.max_sets);
  s->ga = scratch_array<real>(d.max_sets);
  s->gb = scratch_array<real>(d.max_sets);
  s->ops = 0;
  ops = &s->ops;
  model = m;
  scratch = s;
}

template <class K>
void CompiledModel::Impl::make_fixed() {
  using io = typename K::rl_io;
  using deg = typename K::rl_deg;
  using wide = typename K::rl_wide;
  auto m = std::make_shared<typename K::rl_model>();
  fill_common(*m);
  const Data& d = data;
  m->trap = keep<wide>(d.trap);
  m->term_curve = keep<int>(d.term_curve);
  m->ante_power = keep<short>(d.ante_power);
  m->hedge_key = keep<short>(d.hedge_key);
  m->hedge_curve = keep<deg>(d.hedge_curve_q);
  m->hedge_n = static_cast<int>(d.hedge_key.size());
  m->hedge_points = d.hedge_points;
  m->curve = keep<deg>(d.curve_q);
  m->curve_points = d.curve_points;
  m->weight = keep<deg>(d.weight_q);
  m->out_mid = keep<io>(d.out_mid_q);
  m->table = keep<deg>(d.table_q);
  m->support = keep<int>(d.support_q);
  m->xs = keep<wide>(d.xs_q);
  m->xs_abs_rank = keep<unsigned>(d.xs_abs_rank);
  m->sparams = keep<wide>(d.sparams_q);
  m->grid_values = keep<io>(d.grid_q);
  auto s = std::make_shared<typename K::rl_scratch>();
  s->mu = scratch_array<deg>(d.num_terms);
  s->w = scratch_array<deg>(static_cast<std::size_t>(d.num_rules));
  s->agg = scratch_array<deg>(static_cast<std::size_t>(d.points));
  s->slot_w = scratch_array<deg>(d.max_slots);
  s->fired = scratch_array<int>(static_cast<std::size_t>(d.num_rules));
  s->ops = 0;
  ops = &s->ops;
  model = m;
  scratch = s;
}

CompiledModel::CompiledModel(const Fis& fis, const CodegenOptions& options, std::string_view source)
    : impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  impl_->data = detail::build(fis, options, source);
  const bool table = impl_->data.table_mode;
  switch (options.scalar) {
    case Scalar::double_:
      impl_->make_floating<KDouble>();
      impl_->eval = table ? ridelab_cg_eval_double_table : ridelab_cg_eval_double;
      break;
    case Scalar::float_:
      impl_->make_floating<KFloat>();
      impl_->eval = table ? ridelab_cg_eval_float_table : ridelab_cg_eval_float;
      break;
    case Scalar::q15:
      impl_->make_fixed<KQ15>();
      impl_->eval = table ? ridelab_cg_eval_q15_table : ridelab_cg_eval_q15;
      break;
    case Scalar::q31:
      impl_->make_fixed<KQ31>();
      impl_->eval = table ? ridelab_cg_eval_q31_table : ridelab_cg_eval_q31;
      break;
  }
  auto& b = impl_->buffers;
  const auto n = static_cast<std::size_t>(impl_->data.num_inputs);
  const auto m = static_cast<std::size_t>(impl_->data.num_outputs);
  if (options.scalar == Scalar::float_) b.f_in.resize(n), b.f_out.resize(m);
  if (options.scalar == Scalar::q15) b.q15_in.resize(n), b.q15_out.resize(m);
  if (options.scalar == Scalar::q31) b.q31_in.resize(n), b.q31_out.resize(m);
  guard.release();
}

CompiledModel::~CompiledModel() {
  delete impl_;
}
CompiledModel::CompiledModel(CompiledModel&& o) noexcept : impl_(std::exchange(o.impl_, nullptr)) {}
CompiledModel& CompiledModel::operator=(CompiledModel&& o) noexcept {
  if (this != &o) {
    delete impl_;
    impl_ = std::exchange(o.impl_, nullptr);
  }
  return *this;
}

Scalar CompiledModel::scalar() const noexcept {
  return impl_->data.scalar;
}
std::size_t CompiledModel::num_inputs() const noexcept {
  return static_cast<std::size_t>(impl_->data.num_inputs);
}
std::size_t CompiledModel::num_outputs() const noexcept {
  return static_cast<std::size_t>(impl_->data.num_outputs);
}
unsigned long CompiledModel::last_ops() const noexcept {
  return *impl_->ops;
}

std::int64_t CompiledModel::input_code(std::size_t i, double x) const {
  const Data& d = impl_->data;
  const double c = detail::code_of(d.scalar, d.in_min[i], d.in_max[i], x);
  if (std::isnan(c)) return 0;
  return std::llround(std::clamp(c, io_min(d.scalar), io_max(d.scalar)));
}
double CompiledModel::input_value(std::size_t i, std::int64_t code) const {
  const Data& d = impl_->data;
  if (code == static_cast<std::int64_t>(io_max(d.scalar))) return d.in_max[i];
  if (code == static_cast<std::int64_t>(io_min(d.scalar))) return d.in_min[i];
  return detail::value_of(d.scalar, d.in_min[i], d.in_max[i], static_cast<double>(code));
}
double CompiledModel::output_value(std::size_t j, std::int64_t code) const {
  const Data& d = impl_->data;
  return detail::value_of(d.scalar, d.out_min[j], d.out_max[j], static_cast<double>(code));
}

int CompiledModel::evaluate_raw(const void* in, void* out) const {
  *impl_->ops = 0;
  return impl_->eval(impl_->model.get(), in, out, impl_->scratch.get());
}

int CompiledModel::evaluate(const double* in, double* out) const {
  // the C function's own types, through buffers kept for the purpose (no allocation per call):
  // float(x) or the code of x in, the value or the code's value out
  const auto as = [&](auto& ti, auto& to) {
    using T = typename std::decay_t<decltype(ti)>::value_type;
    const bool fixed = is_fixed(scalar());
    for (std::size_t i = 0; i < ti.size(); ++i)
      ti[i] = fixed ? static_cast<T>(input_code(i, in[i])) : static_cast<T>(in[i]);
    const int st = evaluate_raw(ti.data(), to.data());
    for (std::size_t j = 0; j < to.size(); ++j)
      out[j] =
          fixed ? output_value(j, static_cast<std::int64_t>(to[j])) : static_cast<double>(to[j]);
    return st;
  };
  auto& b = impl_->buffers;
  switch (scalar()) {
    case Scalar::double_:
      return evaluate_raw(in, out);
    case Scalar::float_:
      return as(b.f_in, b.f_out);
    case Scalar::q15:
      return as(b.q15_in, b.q15_out);
    case Scalar::q31:
      return as(b.q31_in, b.q31_out);
  }
  return 2;
}

}  // namespace ridelab::codegen
