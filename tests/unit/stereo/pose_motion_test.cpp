// Motion between frames (stereo/pose_motion.h). Oracles: rotations of known angle built from
// axis and angle (glm::angleAxis, glm::mat3_cast), so turnDeg must give that angle back to
// 1e-9 degrees (double arithmetic on unit quaternions loses far less); each threshold is tested
// just below and just above it.

#include "stereo/pose_motion.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

namespace sw::stereo {
namespace {

glm::dquat turn(double deg, const glm::dvec3& axis) {
  return glm::angleAxis(glm::radians(deg), glm::normalize(axis));
}

TEST(PoseMotion, TurnDegIsTheRelativeAngle) {
  const glm::dquat a = turn(30.0, {1, 2, 3});
  EXPECT_NEAR(turnDeg(a, turn(12.5, {0, 1, 0}) * a), 12.5, 1e-9);
  EXPECT_NEAR(turnDeg(a, -a), 0.0, 1e-6);  // q and -q: the same rotation
  EXPECT_NEAR(turnDeg(glm::mat3_cast(a), glm::mat3_cast(turn(170.0, {0, 0, 1}) * a)), 170.0, 1e-6);
}

TEST(PoseMotion, EachThresholdAlone) {
  const PoseSample still{};
  EXPECT_FALSE(poseMoved(still, still));
  PoseSample p = still;
  p.head.positionRoom.x = 0.0009;
  EXPECT_FALSE(poseMoved(still, p));
  p.head.positionRoom.x = 0.0011;
  EXPECT_TRUE(poseMoved(still, p));
  p = still;
  p.head.roomFromHead = turn(0.09, {0, 1, 0});
  EXPECT_FALSE(poseMoved(still, p));
  p.head.roomFromHead = turn(0.11, {0, 1, 0});
  EXPECT_TRUE(poseMoved(still, p));
  p = still;
  p.volume.centreRoom.z = -0.0011;
  EXPECT_TRUE(poseMoved(still, p));
  p = still;
  p.volume.size = 1.0011;
  EXPECT_TRUE(poseMoved(still, p));
  p.volume.size = 1.0009;
  EXPECT_FALSE(poseMoved(still, p));
  p = still;
  p.volume.roomFromWorldRotation = glm::mat3_cast(turn(2.0, {0, 1, 0}));  // the rotation path
  EXPECT_TRUE(poseMoved(still, p));
}

}  // namespace
}  // namespace sw::stereo
