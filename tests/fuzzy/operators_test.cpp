#include <gtest/gtest.h>

#include <vector>

#include "ridelab/fuzzy/operators.hpp"

namespace ridelab::fuzzy {
namespace {

TEST(Operators, TwoArgumentForms) {
  const double a = 0.3, b = 0.6;
  EXPECT_DOUBLE_EQ(apply(Op::min, a, b), 0.3);
  EXPECT_DOUBLE_EQ(apply(Op::max, a, b), 0.6);
  EXPECT_DOUBLE_EQ(apply(Op::prod, a, b), 0.18);
  EXPECT_DOUBLE_EQ(apply(Op::algebraic_product, a, b), 0.18);
  EXPECT_DOUBLE_EQ(apply(Op::probor, a, b), 0.72);
  EXPECT_DOUBLE_EQ(apply(Op::algebraic_sum, a, b), 0.72);
  EXPECT_DOUBLE_EQ(apply(Op::sum, a, b), 0.9);
  EXPECT_DOUBLE_EQ(apply(Op::bounded_difference, a, b), 0.0);
  EXPECT_DOUBLE_EQ(apply(Op::bounded_difference, 0.7, b), 0.3);
  EXPECT_DOUBLE_EQ(apply(Op::bounded_sum, 0.7, b), 1.0);
  EXPECT_DOUBLE_EQ(apply(Op::einstein_product, a, b), 0.18 / (2 - (0.9 - 0.18)));
  EXPECT_DOUBLE_EQ(apply(Op::einstein_sum, a, b), 0.9 / 1.18);
  EXPECT_DOUBLE_EQ(apply(Op::hamacher_product, a, b), 0.18 / (0.9 - 0.18));
  EXPECT_DOUBLE_EQ(apply(Op::hamacher_product, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(apply(Op::hamacher_sum, a, b), (0.9 - 0.36) / (1 - 0.18));
  EXPECT_DOUBLE_EQ(apply(Op::hamacher_sum, 1, 1), 1.0);
  EXPECT_DOUBLE_EQ(apply(Op::drastic_product, 1, b), 0.6);
  EXPECT_DOUBLE_EQ(apply(Op::drastic_product, a, b), 0.0);
  EXPECT_DOUBLE_EQ(apply(Op::drastic_sum, 0, b), 0.6);
  EXPECT_DOUBLE_EQ(apply(Op::drastic_sum, a, b), 1.0);
}

TEST(Operators, ReduceFollowsOctave) {
  const std::vector<double> v = {0.5, 1.0, 0.25};
  EXPECT_DOUBLE_EQ(reduce(Op::min, v), 0.25);
  EXPECT_DOUBLE_EQ(reduce(Op::prod, v), 0.125);
  EXPECT_DOUBLE_EQ(reduce(Op::sum, v), 1.75);
  EXPECT_DOUBLE_EQ(reduce(Op::bounded_sum, v), 1.0);
  EXPECT_DOUBLE_EQ(reduce(Op::algebraic_sum, v), 1.0);
  // Octave's n-ary drastic operators: min if any value is 1 / max if any value is 0.
  EXPECT_DOUBLE_EQ(reduce(Op::drastic_product, v), 0.25);
  EXPECT_DOUBLE_EQ(reduce(Op::drastic_product, std::vector<double>{0.5, 0.5}), 0.0);
  EXPECT_DOUBLE_EQ(reduce(Op::drastic_sum, std::vector<double>{0, 0.5, 0.25}), 0.5);
  EXPECT_DOUBLE_EQ(reduce(Op::drastic_sum, std::vector<double>{0.5, 0.25}), 1.0);
  // identities
  EXPECT_DOUBLE_EQ(reduce(Op::min, {}), 1.0);
  EXPECT_DOUBLE_EQ(reduce(Op::max, {}), 0.0);
  EXPECT_DOUBLE_EQ(reduce(Op::einstein_product, std::vector<double>{0.4}), 0.4);
  EXPECT_DOUBLE_EQ(reduce(Op::hamacher_sum, std::vector<double>{0.4}), 0.4);
}

TEST(Operators, RolesAndNames) {
  for (int i = 0; i <= static_cast<int>(Op::drastic_sum); ++i) {
    const Op op = static_cast<Op>(i);
    EXPECT_EQ(op_from_string(to_string(op)), op);
    EXPECT_NE(op_allowed(OpRole::and_method, op), op_allowed(OpRole::or_method, op));
  }
  EXPECT_TRUE(op_allowed(OpRole::aggregation, Op::probor));
  EXPECT_FALSE(op_allowed(OpRole::implication, Op::max));
  EXPECT_EQ(op_names(OpRole::implication),
            "min, prod, algebraic_product, bounded_difference, einstein_product, "
            "hamacher_product, drastic_product");
}

}  // namespace
}  // namespace ridelab::fuzzy
