#include "ridelab/fuzzy/scale.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ridelab/fuzzy/error.hpp"

namespace ridelab::fuzzy {
namespace {

// A variable v = s p (p physical) rescaled to p. `div`: positions are v / s (an input's scale,
// divided exactly), else v * f with f = 1 / s given exactly (an output's k).
struct Rescale {
  double factor;  // s when div, else 1 / s
  bool div;
  double offset = 0;  // added to every position (an output's b)
  double scaled(double v) const { return div ? v / factor : v * factor; }  // a signed length
  double pos(double v) const { return scaled(v) + offset; }
  double width(double v) const { return div ? v / std::fabs(factor) : v * std::fabs(factor); }
  double slope(double a) const { return div ? a * factor : a / factor; }  // a multiplies v - c
  bool mirrored() const { return factor < 0; }
};

Term rescaled(const Term& t, const Rescale& r) {
  Term o = t;
  auto& p = o.params;
  const auto& q = t.params;
  switch (t.shape) {
    case Shape::trimf:
    case Shape::trapmf:
    case Shape::pimf:
      for (std::size_t i = 0; i < q.size(); ++i)
        p[i] = r.pos(q[i]);
      if (r.mirrored()) std::reverse(p.begin(), p.end());
      break;
    case Shape::gaussmf:
      p = {r.width(q[0]), r.pos(q[1])};
      break;
    case Shape::gauss2mf:
      p = r.mirrored()
              ? std::vector<double>{r.width(q[2]), r.pos(q[3]), r.width(q[0]), r.pos(q[1])}
              : std::vector<double>{r.width(q[0]), r.pos(q[1]), r.width(q[2]), r.pos(q[3])};
      break;
    case Shape::gbellmf:  // |(x - c) / a|: a takes the scale's sign, which the power ignores
      p = {r.scaled(q[0]), q[1], r.pos(q[2])};
      break;
    case Shape::sigmf:
      p = {r.slope(q[0]), r.pos(q[1])};
      break;
    case Shape::dsigmf:
    case Shape::psigmf:
      p = {r.slope(q[0]), r.pos(q[1]), r.slope(q[2]), r.pos(q[3])};
      break;
    case Shape::smf:
    case Shape::zmf:
    case Shape::linsmf:
    case Shape::linzmf:
      p = {r.pos(q[0]), r.pos(q[1])};
      if (r.mirrored()) {
        std::swap(p[0], p[1]);
        o.shape = t.shape == Shape::smf      ? Shape::zmf
                  : t.shape == Shape::zmf    ? Shape::smf
                  : t.shape == Shape::linsmf ? Shape::linzmf
                                             : Shape::linsmf;
      }
      break;
    case Shape::constant:
    case Shape::linear:
      break;  // Sugeno outputs: below
  }
  return o;
}

Variable rescaled(const Variable& v, const Rescale& r) {
  Variable o = v;
  o.min = r.pos(v.min);
  o.max = r.pos(v.max);
  if (o.min > o.max) std::swap(o.min, o.max);
  for (auto& t : o.terms)
    t = rescaled(t, r);
  return o;
}

void check(std::span<const double> scale, std::size_t n, const char* what) {
  if (scale.size() != n)
    throw FisError(std::string("scaled_fis: ") + std::to_string(scale.size()) + " " + what +
                   " scales for " + std::to_string(n) + " " + what + "s");
  for (double s : scale)
    if (!std::isfinite(s) || s == 0)
      throw FisError(std::string("scaled_fis: an ") + what + " scale must be a nonzero number");
}

}  // namespace

Fis scaled_fis(const Fis& fis, std::span<const double> input_scale,
               std::span<const double> output_scale, std::span<const double> output_offset) {
  check(input_scale, fis.inputs().size(), "input");
  check(output_scale, fis.outputs().size(), "output");
  if (!output_offset.empty() && output_offset.size() != fis.outputs().size())
    throw FisError("scaled_fis: " + std::to_string(output_offset.size()) + " output offsets for " +
                   std::to_string(fis.outputs().size()) + " outputs");
  for (double b : output_offset)
    if (!std::isfinite(b)) throw FisError("scaled_fis: an output offset must be a finite number");
  const auto offset = [&](std::size_t j) { return output_offset.empty() ? 0.0 : output_offset[j]; };
  if (fis.type() == FisType::sugeno && fis.defuzz() == Defuzz::wtsum)
    for (std::size_t j = 0; j < fis.outputs().size(); ++j)
      if (offset(j) != 0)
        throw FisError(
            "scaled_fis: an offset on the output of a wtsum Sugeno FIS is not a shift "
            "of its sum");
  FisSpec spec = fis.spec();
  for (std::size_t i = 0; i < spec.inputs.size(); ++i)
    spec.inputs[i] = rescaled(spec.inputs[i], Rescale{input_scale[i], true});
  for (std::size_t j = 0; j < spec.outputs.size(); ++j) {
    const double k = output_scale[j];
    Variable& v = spec.outputs[j];
    const double b = offset(j);
    if (fis.type() == FisType::mamdani) {
      v = rescaled(v, Rescale{k, false, b});
      continue;
    }
    v.min = v.min * k + b;
    v.max = v.max * k + b;
    if (v.min > v.max) std::swap(v.min, v.max);
    for (auto& t : v.terms) {  // z = sum c_i x_i + c0 = sum (c_i s_i) u_i + c0, times k
      if (t.shape == Shape::linear)
        for (std::size_t i = 0; i < input_scale.size(); ++i)
          t.params[i] = k * (t.params[i] * input_scale[i]);
      t.params.back() = t.params.back() * k + b;
    }
  }
  return Fis(std::move(spec));
}

}  // namespace ridelab::fuzzy
