#pragma once
// Membership-function shapes of MATLAB's Fuzzy Logic Toolbox and GNU Octave's
// fuzzy-logic-toolkit, evaluated with MATLAB's formulas (see docs/fuzzy.md).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ridelab::fuzzy {

enum class Shape {
  trimf,     // [a b c]            a <= b <= c
  trapmf,    // [a b c d]          a <= b <= c <= d
  gaussmf,   // [sigma c]          sigma > 0
  gauss2mf,  // [sigma1 c1 sigma2 c2]
  gbellmf,   // [a b c]            a != 0
  sigmf,     // [a c]
  dsigmf,    // [a1 c1 a2 c2]      |sig1 - sig2|
  psigmf,    // [a1 c1 a2 c2]      sig1 * sig2
  pimf,      // [a b c d]          smf([a b]) * zmf([c d])
  smf,       // [a b]
  zmf,       // [a b]
  linsmf,    // [a b]              a <= b
  linzmf,    // [a b]              a <= b
  constant,  // Sugeno output: [c]
  linear,    // Sugeno output: [c1 ... cn c0] = c1*in1 + ... + cn*inn + c0
};

inline constexpr Shape kAllShapes[] = {
    Shape::trimf, Shape::trapmf, Shape::gaussmf, Shape::gauss2mf, Shape::gbellmf,
    Shape::sigmf, Shape::dsigmf, Shape::psigmf,  Shape::pimf,     Shape::smf,
    Shape::zmf,   Shape::linsmf, Shape::linzmf,  Shape::constant, Shape::linear};

std::string_view to_string(Shape s) noexcept;
std::optional<Shape> shape_from_string(std::string_view name) noexcept;
/// "trimf, trapmf, ..." for error messages.
std::string shape_names(bool sugeno_output);

/// Number of parameters a shape takes; `num_inputs` matters only for `linear`.
std::size_t parameter_count(Shape s, std::size_t num_inputs) noexcept;
bool is_sugeno_shape(Shape s) noexcept;  // constant, linear
/// trimf, trapmf, linsmf, linzmf: exactly piecewise linear, so exact defuzzification is analytic.
bool is_piecewise_linear(Shape s) noexcept;

/// A named membership function. Parameters are validated by validate_term().
struct Term {
  std::string name;
  Shape shape = Shape::trimf;
  std::vector<double> params;

  friend bool operator==(const Term&, const Term&) = default;
};

/// Throws FisError (no file/line) when the parameters don't suit the shape: wrong count,
/// NaN/inf, or constraints such as a <= b <= c for trimf. `context` prefixes the message.
void validate_term(const Term& t, std::size_t num_inputs, std::string_view context);

/// MATLAB's trimf.m, region by region (x not NaN).
inline double trimf_value(double a, double b, double c, double x) noexcept {
  if (x == b) return 1.0;
  if (x <= a || x >= c) return 0.0;
  if (x < b) return (x - a) / (b - a);
  return (c - x) / (c - b);
}
/// MATLAB's trapmf.m: the min of the rising and the falling edge (x not NaN).
inline double trapmf_value(double a, double b, double c, double d, double x) noexcept {
  double y1 = 1.0, y2 = 1.0;
  if (x < a)
    y1 = 0.0;
  else if (x < b)
    y1 = (x - a) / (b - a);
  if (x > d)
    y2 = 0.0;
  else if (x > c)
    y2 = (d - x) / (d - c);
  return y1 < y2 ? y1 : y2;
}

/// mu(x) for a membership shape (not constant/linear). NaN in gives NaN out.
double membership(Shape s, std::span<const double> p, double x) noexcept;
inline double membership(const Term& t, double x) noexcept {
  return membership(t.shape, t.params, x);
}

/// Sugeno output value of a constant or linear term at the given inputs.
double sugeno_value(const Term& t, std::span<const double> inputs) noexcept;

/// One knot of a piecewise-linear membership function. Knots are in non-decreasing x; two
/// knots with the same x describe a jump. Between knots the function is linear; before the
/// first and after the last it is constant.
struct Knot {
  double x;
  double y;
};

/// The knots of a piecewise-linear shape (is_piecewise_linear(s)); at most 4.
/// Returns the number written to `out`.
std::size_t piecewise_linear_knots(Shape s, std::span<const double> p, Knot out[4]) noexcept;

}  // namespace ridelab::fuzzy
