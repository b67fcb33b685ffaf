// IllinoisRoot (heliotrope/math/roots.h) against closed-form roots: smooth, kinked and flat
// functions, either sign at the left end, and an exact zero.

#include "heliotrope/math/roots.h"

#include <gtest/gtest.h>

#include <cmath>

namespace heliotrope {
namespace {

TEST(IllinoisRootTest, FindsClosedFormRootsToTheBracketTolerance) {
  int calls = 0;
  const auto cubic = [&](double x) {
    ++calls;
    return x * x * x - 2.0;
  };
  EXPECT_NEAR(IllinoisRoot(cubic, 0.0, 2.0), std::cbrt(2.0), 1e-14);
  EXPECT_LT(calls, 20) << "superlinear: far fewer steps than bisection's 50";
  // Decreasing through the root, and a kink at it.
  EXPECT_NEAR(IllinoisRoot([](double x) { return std::cos(x); }, 0.0, 3.0), M_PI / 2.0, 1e-14);
  EXPECT_NEAR(IllinoisRoot([](double x) { return x < 0.3 ? 0.3 - x : 5.0 * (0.3 - x); }, 0.0, 1.0),
              0.3, 1e-12);  // a kink slows it: linear there
}

TEST(IllinoisRootTest, AnExactZeroIsReturnedAsIs) {
  EXPECT_EQ(IllinoisRoot([](double x) { return x - 0.5; }, 0.0, 1.0), 0.5);
}

TEST(IllinoisRootTest, AFlatSideStillShrinksTheBracket) {
  // Regula falsi alone stalls on one end of a function this bent; Illinois halves it.
  const double root = IllinoisRoot([](double x) { return std::exp(20.0 * x) - 2.0; }, 0.0, 1.0);
  EXPECT_NEAR(root, std::log(2.0) / 20.0, 1e-13);
}

}  // namespace
}  // namespace heliotrope
