// Heading/pitch/roll conventions (orientation.h). Oracle: the CAVE walls as a person standing
// in one names them (left wall faces +x, ceiling faces down, floor faces up with its top edge
// at the front wall), written out by hand; exact where the angles are multiples of 90
// degrees (sinCosDeg returns exact 0 and +-1 there), 1e-15 otherwise (a few ulps of the
// product of three rotations).

#include "stereo/orientation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace sw::stereo {
namespace {

void expectVec(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(Orientation, RestPoseIsIdentity) {
  const glm::dmat3 r = rotationFromHeadingPitchRoll(0.0, 0.0, 0.0);
  EXPECT_EQ(r, glm::dmat3(1.0));
}

TEST(Orientation, HeadingTurnsAboutUpTowardsTheLeftWall) {
  // Heading +90: the front (+z) turns to +x, the right axis (+x) to -z.
  const glm::dmat3 r = rotationFromHeadingPitchRoll(90.0, 0.0, 0.0);
  EXPECT_EQ(r[2], glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(r[0], glm::dvec3(0.0, 0.0, -1.0));
  EXPECT_EQ(r[1], glm::dvec3(0.0, 1.0, 0.0));
  const glm::dmat3 back = rotationFromHeadingPitchRoll(180.0, 0.0, 0.0);
  EXPECT_EQ(back[2], glm::dvec3(0.0, 0.0, -1.0));
  const glm::dmat3 rightWall = rotationFromHeadingPitchRoll(-90.0, 0.0, 0.0);
  EXPECT_EQ(rightWall[2], glm::dvec3(-1.0, 0.0, 0.0));
}

TEST(Orientation, PitchPlusNinetyIsACeilingMinusNinetyAFloor) {
  const glm::dmat3 ceiling = rotationFromHeadingPitchRoll(0.0, 90.0, 0.0);
  EXPECT_EQ(ceiling[2], glm::dvec3(0.0, -1.0, 0.0));  // faces down
  EXPECT_EQ(ceiling[1], glm::dvec3(0.0, 0.0, 1.0));   // top edge towards the back
  const glm::dmat3 floor = rotationFromHeadingPitchRoll(0.0, -90.0, 0.0);
  EXPECT_EQ(floor[2], glm::dvec3(0.0, 1.0, 0.0));   // faces up
  EXPECT_EQ(floor[1], glm::dvec3(0.0, 0.0, -1.0));  // top edge at the front wall
}

TEST(Orientation, RollTurnsThePictureCounterClockwise) {
  const glm::dmat3 r = rotationFromHeadingPitchRoll(0.0, 0.0, 90.0);
  EXPECT_EQ(r[0], glm::dvec3(0.0, 1.0, 0.0));
  EXPECT_EQ(r[1], glm::dvec3(-1.0, 0.0, 0.0));
  EXPECT_EQ(r[2], glm::dvec3(0.0, 0.0, 1.0));
}

TEST(Orientation, OrderIsRollThenPitchThenHeading) {
  // Heading 90 after pitch 90: a ceiling whose top edge points along heading's image of
  // +z, i.e. +x. Applying heading first would leave the top edge at +z.
  const glm::dmat3 r = rotationFromHeadingPitchRoll(90.0, 90.0, 0.0);
  EXPECT_EQ(r[2], glm::dvec3(0.0, -1.0, 0.0));
  EXPECT_EQ(r[1], glm::dvec3(1.0, 0.0, 0.0));
}

TEST(Orientation, GeneralAnglesAreOrthonormalRotations) {
  const glm::dmat3 r = rotationFromHeadingPitchRoll(33.0, -12.5, 71.0);
  EXPECT_NEAR(glm::determinant(r), 1.0, 1e-15);
  const glm::dmat3 shouldBeIdentity = glm::transpose(r) * r;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(shouldBeIdentity[c][k], c == k ? 1.0 : 0.0, 1e-15);
  // Heading alone: the front is (sin h, 0, cos h).
  const double h = 33.0 * std::numbers::pi / 180.0;
  expectVec(rotationFromHeadingPitchRoll(33.0, 0.0, 0.0)[2],
            glm::dvec3(std::sin(h), 0.0, std::cos(h)), 1e-15);
}

TEST(Orientation, SinCosDegIsExactAtQuarterTurnsAndReducesAngles) {
  double s, c;
  sinCosDeg(-270.0, s, c);
  EXPECT_EQ(s, 1.0);
  EXPECT_EQ(c, 0.0);
  sinCosDeg(720.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  sinCosDeg(30.0, s, c);
  EXPECT_NEAR(s, 0.5, 1e-15);
}

TEST(Orientation, LookAtPointsTheHeadsMinusZAtTheTarget) {
  const glm::dvec3 from(1.0, 2.0, 3.0);
  const glm::dvec3 to(-1.0, 1.0, 0.0);
  const auto q = lookAtOrientation(from, to, glm::dvec3(0.0, 1.0, 0.0));
  ASSERT_TRUE(q);
  expectVec(*q * glm::dvec3(0.0, 0.0, -1.0), glm::normalize(to - from), 1e-14);
  // The head's right axis stays horizontal (up is as close to +y as it can be).
  EXPECT_NEAR((*q * glm::dvec3(1.0, 0.0, 0.0)).y, 0.0, 1e-14);
  EXPECT_GT((*q * glm::dvec3(0.0, 1.0, 0.0)).y, 0.0);
  EXPECT_FALSE(lookAtOrientation(from, from, glm::dvec3(0.0, 1.0, 0.0)));
  EXPECT_FALSE(
      lookAtOrientation(from, from + glm::dvec3(0.0, -2.0, 0.0), glm::dvec3(0.0, 1.0, 0.0)));
}

}  // namespace
}  // namespace sw::stereo
