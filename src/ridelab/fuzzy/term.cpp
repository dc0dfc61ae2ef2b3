#include "ridelab/fuzzy/term.hpp"

#include <cmath>
#include <limits>

#include "ridelab/fuzzy/error.hpp"

namespace ridelab::fuzzy {
namespace {

struct ShapeInfo {
  Shape shape;
  std::string_view name;
  std::size_t params;  // 0 for linear (depends on the number of inputs)
};

constexpr ShapeInfo kShapes[] = {
    {Shape::trimf, "trimf", 3},     {Shape::trapmf, "trapmf", 4},
    {Shape::gaussmf, "gaussmf", 2}, {Shape::gauss2mf, "gauss2mf", 4},
    {Shape::gbellmf, "gbellmf", 3}, {Shape::sigmf, "sigmf", 2},
    {Shape::dsigmf, "dsigmf", 4},   {Shape::psigmf, "psigmf", 4},
    {Shape::pimf, "pimf", 4},       {Shape::smf, "smf", 2},
    {Shape::zmf, "zmf", 2},         {Shape::linsmf, "linsmf", 2},
    {Shape::linzmf, "linzmf", 2},   {Shape::constant, "constant", 1},
    {Shape::linear, "linear", 0},
};

const ShapeInfo& info(Shape s) noexcept {
  return kShapes[static_cast<int>(s)];
}

double sig(double a, double c, double x) noexcept {
  return 1.0 / (1.0 + std::exp(-a * (x - c)));
}

// MATLAB smf.m
double smf(double a, double b, double x) noexcept {
  if (a >= b) return x >= (a + b) / 2 ? 1.0 : 0.0;
  if (x <= a) return 0.0;
  if (x <= (a + b) / 2) {
    const double t = (x - a) / (b - a);
    return 2 * t * t;
  }
  if (x <= b) {
    const double t = (b - x) / (b - a);
    return 1 - 2 * t * t;
  }
  return 1.0;
}

// MATLAB zmf.m
double zmf(double a, double b, double x) noexcept {
  if (a >= b) return x <= (a + b) / 2 ? 1.0 : 0.0;
  if (x <= a) return 1.0;
  if (x <= (a + b) / 2) {
    const double t = (x - a) / (b - a);
    return 1 - 2 * t * t;
  }
  if (x <= b) {
    const double t = (b - x) / (b - a);
    return 2 * t * t;
  }
  return 0.0;
}

}  // namespace

std::string_view to_string(Shape s) noexcept {
  return info(s).name;
}

std::optional<Shape> shape_from_string(std::string_view name) noexcept {
  for (const auto& i : kShapes)
    if (i.name == name) return i.shape;
  return std::nullopt;
}

std::string shape_names(bool sugeno_output) {
  std::string s;
  for (const auto& i : kShapes) {
    if (is_sugeno_shape(i.shape) != sugeno_output) continue;
    if (!s.empty()) s += ", ";
    s += i.name;
  }
  return s;
}

std::size_t parameter_count(Shape s, std::size_t num_inputs) noexcept {
  return s == Shape::linear ? num_inputs + 1 : info(s).params;
}

bool is_sugeno_shape(Shape s) noexcept {
  return s == Shape::constant || s == Shape::linear;
}

bool is_piecewise_linear(Shape s) noexcept {
  return s == Shape::trimf || s == Shape::trapmf || s == Shape::linsmf || s == Shape::linzmf;
}

void validate_term(const Term& t, std::size_t num_inputs, std::string_view context) {
  const auto fail = [&](const std::string& what) {
    throw FisError(std::string(context) + "term '" + t.name + "' (" +
                   std::string(to_string(t.shape)) + "): " + what);
  };
  const std::size_t n = parameter_count(t.shape, num_inputs);
  if (t.params.size() != n)
    fail("expected " + std::to_string(n) + " parameter" + (n == 1 ? "" : "s") + ", got " +
         std::to_string(t.params.size()));
  for (double v : t.params)
    if (!std::isfinite(v)) fail("parameters must be finite numbers (found NaN or infinity)");
  const auto& p = t.params;
  switch (t.shape) {
    case Shape::trimf:
      if (!(p[0] <= p[1] && p[1] <= p[2])) fail("expected a <= b <= c in [a b c]");
      break;
    case Shape::trapmf:
      if (!(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]))
        fail("expected a <= b <= c <= d in [a b c d]");
      break;
    case Shape::gaussmf:
      if (p[0] == 0) fail("sigma must not be zero");
      break;
    case Shape::gauss2mf:
      if (p[0] == 0 || p[2] == 0) fail("sigma1 and sigma2 must not be zero");
      break;
    case Shape::gbellmf:
      if (p[0] == 0) fail("a (the width) must not be zero");
      break;
    case Shape::linsmf:
    case Shape::linzmf:
      if (!(p[0] <= p[1])) fail("expected a <= b in [a b]");
      break;
    default:
      break;
  }
}

double membership(Shape s, std::span<const double> p, double x) noexcept {
  if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  switch (s) {
    case Shape::trimf:
      return trimf_value(p[0], p[1], p[2], x);
    case Shape::trapmf:
      return trapmf_value(p[0], p[1], p[2], p[3], x);
    case Shape::gaussmf: {
      const double d = x - p[1];
      return std::exp(-(d * d) / (2 * p[0] * p[0]));
    }
    case Shape::gauss2mf: {
      double y1 = 1.0, y2 = 1.0;
      if (x <= p[1]) {
        const double d = x - p[1];
        y1 = std::exp(-(d * d) / (2 * p[0] * p[0]));
      }
      if (x >= p[3]) {
        const double d = x - p[3];
        y2 = std::exp(-(d * d) / (2 * p[2] * p[2]));
      }
      return y1 * y2;
    }
    case Shape::gbellmf: {  // MATLAB gbellmf.m: 1 / (1 + (((x - c)/a)^2)^b)
      const double t = (x - p[2]) / p[0];
      return 1.0 / (1.0 + std::pow(t * t, p[1]));
    }
    case Shape::sigmf:
      return sig(p[0], p[1], x);
    case Shape::dsigmf:
      return std::fabs(sig(p[0], p[1], x) - sig(p[2], p[3], x));
    case Shape::psigmf:
      return sig(p[0], p[1], x) * sig(p[2], p[3], x);
    case Shape::pimf:
      return smf(p[0], p[1], x) * zmf(p[2], p[3], x);
    case Shape::smf:
      return smf(p[0], p[1], x);
    case Shape::zmf:
      return zmf(p[0], p[1], x);
    case Shape::linsmf: {
      const double a = p[0], b = p[1];
      if (x < a) return 0.0;
      if (x >= b) return 1.0;
      return (x - a) / (b - a);
    }
    case Shape::linzmf: {
      const double a = p[0], b = p[1];
      if (x <= a) return 1.0;
      if (x > b) return 0.0;
      return (b - x) / (b - a);
    }
    case Shape::constant:
    case Shape::linear:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double sugeno_value(const Term& t, std::span<const double> inputs) noexcept {
  if (t.shape == Shape::constant) return t.params[0];
  double s = 0.0;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    s += t.params[i] * inputs[i];
  return s + t.params[inputs.size()];
}

std::size_t piecewise_linear_knots(Shape s, std::span<const double> p, Knot out[4]) noexcept {
  switch (s) {
    case Shape::trimf:
      out[0] = {p[0], 0.0};
      out[1] = {p[1], 1.0};
      out[2] = {p[2], 0.0};
      return 3;
    case Shape::trapmf:
      out[0] = {p[0], 0.0};
      out[1] = {p[1], 1.0};
      out[2] = {p[2], 1.0};
      out[3] = {p[3], 0.0};
      return 4;
    case Shape::linsmf:
      out[0] = {p[0], 0.0};
      out[1] = {p[1], 1.0};
      return 2;
    case Shape::linzmf:
      out[0] = {p[0], 1.0};
      out[1] = {p[1], 0.0};
      return 2;
    default:
      return 0;
  }
}

}  // namespace ridelab::fuzzy
