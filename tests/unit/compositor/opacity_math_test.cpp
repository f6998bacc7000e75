// The fast segment opacity against the exact value 1 - e^y computed with std::expm1 in
// double, over the whole range the compositor feeds it (y from -100 to 0, dense near 0 where
// the series takes over, and the branch points). The bound 3e-7 is what its header promises.

#include "compositor/opacity_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sw::compositor {
namespace {

TEST(OpacityMath, MatchesExpm1EverywhereItIsUsed) {
  double worst = 0.0;
  const auto check = [&](float y) {
    const double exact = -std::expm1(static_cast<double>(y));
    const double got = opacityFromLogTransparency(y);
    worst = std::max(worst, std::abs(got - exact));
    ASSERT_NEAR(got, exact, 3e-7) << "y = " << y;
    ASSERT_GE(got, 0.0);
    ASSERT_LE(got, 1.0);
  };
  for (int i = 0; i <= 200000; ++i) check(-100.0f * static_cast<float>(i) / 200000.0f);
  for (int i = 0; i <= 100000; ++i) check(-0.1f * static_cast<float>(i) / 100000.0f);
  for (float y : {-0.0625f, std::nextafter(-0.0625f, 0.0f), std::nextafter(-0.0625f, -1.0f), -87.0f,
                  -86.9f, -1e-30f, -0.0f})
    check(y);
  EXPECT_EQ(opacityFromLogTransparency(-std::numeric_limits<float>::infinity()), 1.0f);
  EXPECT_EQ(opacityFromLogTransparency(0.0f), 0.0f);
  std::printf("worst absolute error %.3g\n", worst);
}

}  // namespace
}  // namespace sw::compositor
