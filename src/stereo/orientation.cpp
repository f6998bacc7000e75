#include "stereo/orientation.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace sw::stereo {

void sinCosDeg(double angleDeg, double& sine, double& cosine) {
  double reduced = std::fmod(angleDeg, 360.0);
  if (reduced < 0.0) reduced += 360.0;
  if (reduced == 0.0) {
    sine = 0.0;
    cosine = 1.0;
  } else if (reduced == 90.0) {
    sine = 1.0;
    cosine = 0.0;
  } else if (reduced == 180.0) {
    sine = 0.0;
    cosine = -1.0;
  } else if (reduced == 270.0) {
    sine = -1.0;
    cosine = 0.0;
  } else {
    const double radians = reduced * std::numbers::pi / 180.0;
    sine = std::sin(radians);
    cosine = std::cos(radians);
  }
}

namespace {
// glm matrices are column-major: m[column][row].
glm::dmat3 rotationX(double angleDeg) {
  double s, c;
  sinCosDeg(angleDeg, s, c);
  return glm::dmat3(glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(0.0, c, s), glm::dvec3(0.0, -s, c));
}
glm::dmat3 rotationZ(double angleDeg) {
  double s, c;
  sinCosDeg(angleDeg, s, c);
  return glm::dmat3(glm::dvec3(c, s, 0.0), glm::dvec3(-s, c, 0.0), glm::dvec3(0.0, 0.0, 1.0));
}
}  // namespace

glm::dmat3 rotationAboutUp(double angleDeg) {
  double s, c;
  sinCosDeg(angleDeg, s, c);
  return glm::dmat3(glm::dvec3(c, 0.0, -s), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(s, 0.0, c));
}

glm::dmat3 rotationFromHeadingPitchRoll(double headingDeg, double pitchDeg, double rollDeg) {
  return rotationAboutUp(headingDeg) * rotationX(pitchDeg) * rotationZ(rollDeg);
}

std::optional<glm::dquat> lookAtOrientation(const glm::dvec3& fromRoom, const glm::dvec3& toRoom,
                                            const glm::dvec3& upRoom) {
  const glm::dvec3 sight = toRoom - fromRoom;
  if (glm::length(sight) == 0.0) return std::nullopt;
  const glm::dvec3 forward = glm::normalize(sight);
  const glm::dvec3 side = glm::cross(forward, upRoom);
  if (glm::length(side) <= 1e-12 * glm::length(upRoom)) return std::nullopt;
  const glm::dvec3 right = glm::normalize(side);
  const glm::dvec3 up = glm::cross(right, forward);
  return glm::normalize(glm::quat_cast(glm::dmat3(right, up, -forward)));
}

}  // namespace sw::stereo
