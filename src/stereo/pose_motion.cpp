#include "stereo/pose_motion.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace sw::stereo {

namespace {
constexpr double kDegPerRad = 57.29577951308232;
}

double turnDeg(const glm::dquat& a, const glm::dquat& b) {
  // |<a, b>| = cos(angle / 2) for unit quaternions; q and -q are the same rotation.
  const double c = std::min(1.0, std::abs(glm::dot(glm::normalize(a), glm::normalize(b))));
  return 2.0 * std::acos(c) * kDegPerRad;
}

double turnDeg(const glm::dmat3& a, const glm::dmat3& b) {
  // The relative rotation R = b a^T has trace 1 + 2 cos(angle).
  const glm::dmat3 r = b * glm::transpose(a);
  const double c = std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * kDegPerRad;
}

bool poseMoved(const PoseSample& before, const PoseSample& after,
               const MotionThresholds& thresholds) {
  if (glm::distance(before.head.positionRoom, after.head.positionRoom) > thresholds.positionM)
    return true;
  if (turnDeg(before.head.roomFromHead, after.head.roomFromHead) > thresholds.angleDeg) return true;
  if (glm::distance(before.volume.centreRoom, after.volume.centreRoom) > thresholds.positionM)
    return true;
  if (std::abs(after.volume.size / before.volume.size - 1.0) > thresholds.relativeSize) return true;
  return turnDeg(before.volume.roomFromWorldRotation, after.volume.roomFromWorldRotation) >
         thresholds.angleDeg;
}

}  // namespace sw::stereo
