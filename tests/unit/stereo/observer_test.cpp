// Eyes of a tracked head. Oracle: eye positions worked out by hand for heads turned by
// quarter turns (where the quaternion rotation is exact up to the rounding of sqrt(1/2),
// hence 1e-15 m) and the definition midpoint = mono.

#include "stereo/observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>

namespace sw::stereo {
namespace {

void expectVec(const glm::dvec3& actual, const glm::dvec3& expected) {
  EXPECT_NEAR(actual.x, expected.x, 1e-15);
  EXPECT_NEAR(actual.y, expected.y, 1e-15);
  EXPECT_NEAR(actual.z, expected.z, 1e-15);
}

TEST(Observer, EyesSitAtHalfTheIodAlongTheHeadsRightAxis) {
  Observer o;
  o.head.positionRoom = {0.0, 1.7, 0.5};
  EXPECT_EQ(o.iod, 0.064);
  expectVec(eyeRoom(o, Eye::kLeft), {-0.032, 1.7, 0.5});
  expectVec(eyeRoom(o, Eye::kRight), {0.032, 1.7, 0.5});
  expectVec(eyeRoom(o, Eye::kMono), {0.0, 1.7, 0.5});
}

TEST(Observer, TurnedHeadCarriesItsEyes) {
  Observer o;
  o.iod = 0.07;
  o.head.positionRoom = {1.0, 1.5, 0.0};
  // Turned 90 degrees to the left (about +y): the head's right axis points along -z.
  o.head.roomFromHead = glm::angleAxis(std::acos(-1.0) / 2.0, glm::dvec3(0.0, 1.0, 0.0));
  expectVec(eyeRoom(o, Eye::kLeft), {1.0, 1.5, 0.035});
  expectVec(eyeRoom(o, Eye::kRight), {1.0, 1.5, -0.035});
}

TEST(Observer, OffsetsAreInTheHeadFrameAndMonoIsTheirMidpoint) {
  Observer o;
  o.head.positionRoom = {0.0, 0.0, 0.0};
  o.head.roomFromHead = glm::angleAxis(std::acos(-1.0), glm::dvec3(0.0, 1.0, 0.0));  // facing +z
  o.leftEyeOffsetHead = {0.0, 0.01, 0.0};
  o.rightEyeOffsetHead = {0.002, 0.0, -0.01};
  // Head frame: left (-0.032, 0.01, 0), right (0.034, 0, -0.01); turned 180: x and z flip.
  expectVec(eyeHead(o, Eye::kLeft), {-0.032, 0.01, 0.0});
  expectVec(eyeRoom(o, Eye::kLeft), {0.032, 0.01, 0.0});
  expectVec(eyeRoom(o, Eye::kRight), {-0.034, 0.0, 0.01});
  expectVec(eyeRoom(o, Eye::kMono), 0.5 * (eyeRoom(o, Eye::kLeft) + eyeRoom(o, Eye::kRight)));
}

TEST(Observer, EyeNamesRoundTrip) {
  for (Eye eye : {Eye::kLeft, Eye::kRight, Eye::kMono}) EXPECT_EQ(eyeFromName(eyeName(eye)), eye);
  EXPECT_FALSE(eyeFromName("centre"));
  EXPECT_FALSE(eyeFromName("Left"));
}

}  // namespace
}  // namespace sw::stereo
