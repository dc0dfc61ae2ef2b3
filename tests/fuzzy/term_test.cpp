// Membership shapes against MATLAB's definitions: rows {shape, params, x, mu}, including the
// ends of every piece, NaN and infinities.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/term.hpp"

namespace ridelab::fuzzy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  Shape shape;
  std::vector<double> params;
  double x;
  double mu;
};

double sig(double a, double c, double x) {
  return 1 / (1 + std::exp(-a * (x - c)));
}

const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      // trimf [a b c]
      {Shape::trimf, {0, 1, 3}, -kInf, 0},
      {Shape::trimf, {0, 1, 3}, 0, 0},
      {Shape::trimf, {0, 1, 3}, 0.25, 0.25},
      {Shape::trimf, {0, 1, 3}, 1, 1},
      {Shape::trimf, {0, 1, 3}, 2, 0.5},
      {Shape::trimf, {0, 1, 3}, 3, 0},
      {Shape::trimf, {0, 1, 3}, kInf, 0},
      {Shape::trimf, {0, 0, 2}, 0, 1},  // left shoulder: a == b, MATLAB gives 1 at b
      {Shape::trimf, {0, 0, 2}, 1, 0.5},
      {Shape::trimf, {0, 2, 2}, 2, 1},
      {Shape::trimf, {0, 2, 2}, 2.5, 0},
      {Shape::trimf, {-1.5, -1, -0.5}, -1, 1},  // the paper's NM
      // trapmf [a b c d]
      {Shape::trapmf, {0, 1, 2, 4}, -1, 0},
      {Shape::trapmf, {0, 1, 2, 4}, 0, 0},
      {Shape::trapmf, {0, 1, 2, 4}, 0.5, 0.5},
      {Shape::trapmf, {0, 1, 2, 4}, 1, 1},
      {Shape::trapmf, {0, 1, 2, 4}, 1.5, 1},
      {Shape::trapmf, {0, 1, 2, 4}, 3, 0.5},
      {Shape::trapmf, {0, 1, 2, 4}, 4, 0},
      {Shape::trapmf, {0, 1, 2, 4}, kInf, 0},
      {Shape::trapmf, {0, 0, 1, 1}, 0, 1},
      {Shape::trapmf, {0, 0, 1, 1}, 1, 1},
      {Shape::trapmf, {0, 0, 1, 1}, 1.5, 0},
      {Shape::trapmf, {-1, 0, 1, 2}, -kInf, 0},
      // gaussmf [sigma c]
      {Shape::gaussmf, {2, 1}, 1, 1},
      {Shape::gaussmf, {2, 1}, 3, std::exp(-0.5)},
      {Shape::gaussmf, {2, 1}, -1, std::exp(-0.5)},
      {Shape::gaussmf, {2, 1}, kInf, 0},
      {Shape::gaussmf, {2, 1}, -kInf, 0},
      // gauss2mf [s1 c1 s2 c2]: flat between c1 and c2
      {Shape::gauss2mf, {1, 0, 2, 3}, 0, 1},
      {Shape::gauss2mf, {1, 0, 2, 3}, 1.5, 1},
      {Shape::gauss2mf, {1, 0, 2, 3}, 3, 1},
      {Shape::gauss2mf, {1, 0, 2, 3}, -1, std::exp(-0.5)},
      {Shape::gauss2mf, {1, 0, 2, 3}, 5, std::exp(-0.5)},
      {Shape::gauss2mf, {1, 0, 2, 3}, kInf, 0},
      // gbellmf [a b c]: 1/(1+|(x-c)/a|^2b)
      {Shape::gbellmf, {2, 3, 1}, 1, 1},
      {Shape::gbellmf, {2, 3, 1}, 3, 0.5},
      {Shape::gbellmf, {2, 3, 1}, -1, 0.5},
      {Shape::gbellmf, {2, 1, 0}, 4, 1.0 / 5},
      {Shape::gbellmf, {2, 3, 1}, kInf, 0},
      // sigmf [a c]
      {Shape::sigmf, {2, 1}, 1, 0.5},
      {Shape::sigmf, {2, 1}, 2, sig(2, 1, 2)},
      {Shape::sigmf, {2, 1}, kInf, 1},
      {Shape::sigmf, {2, 1}, -kInf, 0},
      {Shape::sigmf, {-2, 1}, kInf, 0},
      // dsigmf |sig1 - sig2|, psigmf sig1*sig2
      {Shape::dsigmf, {5, 2, 5, 7}, 4.5, std::fabs(sig(5, 2, 4.5) - sig(5, 7, 4.5))},
      {Shape::dsigmf, {5, 2, 5, 7}, 2, std::fabs(0.5 - sig(5, 7, 2))},
      {Shape::dsigmf, {5, 2, 5, 7}, kInf, 0},
      {Shape::psigmf, {2, 3, -5, 8}, 5, sig(2, 3, 5) * sig(-5, 8, 5)},
      {Shape::psigmf, {2, 3, -5, 8}, -kInf, 0},
      // smf [a b]
      {Shape::smf, {1, 3}, 0, 0},
      {Shape::smf, {1, 3}, 1, 0},
      {Shape::smf, {1, 3}, 1.5, 0.125},
      {Shape::smf, {1, 3}, 2, 0.5},
      {Shape::smf, {1, 3}, 2.5, 0.875},
      {Shape::smf, {1, 3}, 3, 1},
      {Shape::smf, {1, 3}, kInf, 1},
      {Shape::smf, {3, 1}, 1.9, 0},  // a >= b: a step at (a+b)/2, as MATLAB
      {Shape::smf, {3, 1}, 2, 1},
      // zmf [a b]
      {Shape::zmf, {1, 3}, 0, 1},
      {Shape::zmf, {1, 3}, 1.5, 0.875},
      {Shape::zmf, {1, 3}, 2, 0.5},
      {Shape::zmf, {1, 3}, 2.5, 0.125},
      {Shape::zmf, {1, 3}, 3, 0},
      {Shape::zmf, {1, 3}, -kInf, 1},
      {Shape::zmf, {3, 1}, 2, 1},
      {Shape::zmf, {3, 1}, 2.1, 0},
      // pimf = smf([a b]) * zmf([c d])
      {Shape::pimf, {0, 2, 4, 8}, 0, 0},
      {Shape::pimf, {0, 2, 4, 8}, 1, 0.5},
      {Shape::pimf, {0, 2, 4, 8}, 3, 1},
      {Shape::pimf, {0, 2, 4, 8}, 6, 0.5},
      {Shape::pimf, {0, 2, 4, 8}, 8, 0},
      {Shape::pimf, {0, 2, 4, 8}, kInf, 0},
      // linsmf, linzmf [a b]
      {Shape::linsmf, {1, 3}, 0, 0},
      {Shape::linsmf, {1, 3}, 1, 0},
      {Shape::linsmf, {1, 3}, 2, 0.5},
      {Shape::linsmf, {1, 3}, 3, 1},
      {Shape::linsmf, {1, 3}, kInf, 1},
      {Shape::linsmf, {1, 1}, 1, 1},
      {Shape::linzmf, {1, 3}, 0, 1},
      {Shape::linzmf, {1, 3}, 1, 1},
      {Shape::linzmf, {1, 3}, 2.5, 0.25},
      {Shape::linzmf, {1, 3}, 3, 0},
      {Shape::linzmf, {1, 3}, -kInf, 1},
  };
  return r;
}

TEST(Term, MembershipTable) {
  for (const Row& r : rows()) {
    const double mu = membership(r.shape, r.params, r.x);
    EXPECT_NEAR(mu, r.mu, 1e-15) << to_string(r.shape) << " at x = " << r.x;
  }
}

TEST(Term, NaNGivesNaNForEveryShape) {
  for (const Row& r : rows())
    EXPECT_TRUE(std::isnan(membership(r.shape, r.params, kNaN)));
}

TEST(Term, PiecewiseLinearKnotsAgreeWithMembership) {
  for (const Row& r : rows()) {
    if (!is_piecewise_linear(r.shape) || !std::isfinite(r.x)) continue;
    Knot k[4];
    const std::size_t n = piecewise_linear_knots(r.shape, r.params, k);
    ASSERT_GE(n, 2u);
    // Interpolate the knots away from jumps and compare.
    for (double t = -1; t <= 5; t += 0.125) {
      bool at_knot = false;
      for (std::size_t i = 0; i < n; ++i)
        at_knot = at_knot || k[i].x == t;
      if (at_knot) continue;
      double y = t < k[0].x ? k[0].y : k[n - 1].y;
      for (std::size_t i = 0; i + 1 < n; ++i)
        if (t > k[i].x && t < k[i + 1].x)
          y = k[i].y + (k[i + 1].y - k[i].y) * (t - k[i].x) / (k[i + 1].x - k[i].x);
      EXPECT_NEAR(y, membership(r.shape, r.params, t), 1e-15) << to_string(r.shape) << " " << t;
    }
  }
}

TEST(Term, NamesRoundTrip) {
  for (Shape s : kAllShapes)
    EXPECT_EQ(shape_from_string(to_string(s)), s);
  EXPECT_FALSE(shape_from_string("rampmf"));
}

TEST(Term, SugenoValues) {
  const Term c{"c", Shape::constant, {2.5}};
  const Term l{"l", Shape::linear, {1, -2, 0.5}};
  const double in[] = {3, 4};
  EXPECT_EQ(sugeno_value(c, in), 2.5);
  EXPECT_EQ(sugeno_value(l, in), 3 - 8 + 0.5);
}

TEST(Term, ValidationRejectsBadParameters) {
  const auto bad = [](Shape s, std::vector<double> p, const char* needle) {
    try {
      validate_term(Term{"t", s, std::move(p)}, 2, "input 1: ");
      ADD_FAILURE() << "accepted " << to_string(s);
    } catch (const FisError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  bad(Shape::trimf, {0, 1}, "expected 3 parameters, got 2");
  bad(Shape::trimf, {2, 1, 3}, "a <= b <= c");
  bad(Shape::trapmf, {0, 2, 1, 3}, "a <= b <= c <= d");
  bad(Shape::gaussmf, {0, 1}, "sigma");
  bad(Shape::gbellmf, {0, 1, 1}, "width");
  bad(Shape::trimf, {0, kNaN, 1}, "finite");
  bad(Shape::sigmf, {kInf, 0}, "finite");
  bad(Shape::linsmf, {2, 1}, "a <= b");
  bad(Shape::linear, {1, 2}, "expected 3 parameters");
  EXPECT_NO_THROW(validate_term(Term{"t", Shape::trimf, {0, 0, 0}}, 1, ""));
}

}  // namespace
}  // namespace ridelab::fuzzy
