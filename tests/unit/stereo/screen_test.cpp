// Screens from corners and from centre + size + angles, and the rectangle check. Oracles:
// hand-written corners of simple screens; exact where only multiples of 90 degrees are
// involved, 1e-15 m otherwise (rounding of a rotation of lengths near 1 m).

#include "stereo/screen.h"

#include <gtest/gtest.h>

namespace sw::stereo {
namespace {

TEST(Screen, CentreFormAtRestLiesInAZPlaneFacingPlusZ) {
  const Screen s = screenFromCentre("monitor", glm::dvec3(0.0, 1.0, -0.5), 0.6, 0.34, 0, 0, 0);
  EXPECT_EQ(s.lowerLeftRoom, glm::dvec3(-0.3, 1.0 - 0.17, -0.5));
  EXPECT_EQ(s.lowerRightRoom, glm::dvec3(0.3, 1.0 - 0.17, -0.5));
  EXPECT_EQ(s.upperLeftRoom, glm::dvec3(-0.3, 1.0 + 0.17, -0.5));
  EXPECT_EQ(s.normalRoom(), glm::dvec3(0.0, 0.0, 1.0));
  EXPECT_NEAR(s.width(), 0.6, 1e-15);
  EXPECT_NEAR(s.height(), 0.34, 1e-15);
  EXPECT_EQ(s.centreRoom(), glm::dvec3(0.0, 1.0, -0.5));
  EXPECT_FALSE(rectangleProblem(s));
}

TEST(Screen, CentreFormWithHeadingNinetyIsTheCaveLeftWall) {
  // Oracle: the corners of cave-4wall-stereo.toml's left wall.
  const Screen s = screenFromCentre("left", glm::dvec3(-1.5, 1.5, 0.0), 3.0, 3.0, 90.0, 0, 0);
  EXPECT_EQ(s.lowerLeftRoom, glm::dvec3(-1.5, 0.0, 1.5));
  EXPECT_EQ(s.lowerRightRoom, glm::dvec3(-1.5, 0.0, -1.5));
  EXPECT_EQ(s.upperLeftRoom, glm::dvec3(-1.5, 3.0, 1.5));
  EXPECT_EQ(s.upperRightRoom(), glm::dvec3(-1.5, 3.0, -1.5));
  EXPECT_EQ(s.normalRoom(), glm::dvec3(1.0, 0.0, 0.0));
}

TEST(Screen, CentreFormWithPitchMinusNinetyIsTheCaveFloor) {
  const Screen s = screenFromCentre("floor", glm::dvec3(0.0, 0.0, 0.0), 3.0, 3.0, 0, -90.0, 0);
  EXPECT_EQ(s.lowerLeftRoom, glm::dvec3(-1.5, 0.0, 1.5));
  EXPECT_EQ(s.lowerRightRoom, glm::dvec3(1.5, 0.0, 1.5));
  EXPECT_EQ(s.upperLeftRoom, glm::dvec3(-1.5, 0.0, -1.5));
  EXPECT_EQ(s.normalRoom(), glm::dvec3(0.0, 1.0, 0.0));
}

TEST(Screen, SignedDistanceIsPositiveInFront) {
  const Screen s = screenFromCorners("s", {-1, -1, -2}, {1, -1, -2}, {-1, 1, -2});
  EXPECT_DOUBLE_EQ(signedDistanceToPlane(s, {0.3, 0.2, 0.5}), 2.5);
  EXPECT_DOUBLE_EQ(signedDistanceToPlane(s, {0.0, 0.0, -3.0}), -1.0);
}

TEST(Screen, RectangleProblemNamesZeroEdgesAndSkewCorners) {
  const auto zeroWidth = rectangleProblem(screenFromCorners("s", {0, 0, 0}, {0, 0, 0}, {0, 1, 0}));
  ASSERT_TRUE(zeroWidth);
  EXPECT_NE(zeroWidth->find("lower_left -> lower_right has zero length"), std::string::npos);
  const auto zeroHeight = rectangleProblem(screenFromCorners("s", {0, 0, 0}, {1, 0, 0}, {0, 0, 0}));
  ASSERT_TRUE(zeroHeight);
  EXPECT_NE(zeroHeight->find("lower_left -> upper_left has zero length"), std::string::npos);
  // Tolerance 1e-6 relative in the cosine: 2e-6 of skew fails, 5e-7 passes.
  const auto skew = rectangleProblem(screenFromCorners("s", {0, 0, 0}, {1, 0, 0}, {2e-6, 1, 0}));
  ASSERT_TRUE(skew);
  EXPECT_NE(skew->find("not perpendicular"), std::string::npos);
  EXPECT_FALSE(rectangleProblem(screenFromCorners("s", {0, 0, 0}, {1, 0, 0}, {5e-7, 1, 0})));
  // Relative: the same skew angle on a 100 m screen is judged alike.
  EXPECT_FALSE(rectangleProblem(screenFromCorners("s", {0, 0, 0}, {100, 0, 0}, {5e-5, 100, 0})));
}

}  // namespace
}  // namespace sw::stereo
