#pragma once
// A screen: one physical display rectangle of the installation, in the room frame (metres),
// given by three corners as docs/rendering-contract.md's off-axis camera takes them: lower-left LL,
// lower-right LR, upper-left UL. "Lower" and "left" are as a viewer in front of the screen
// sees the picture; the front is the side the normal (LR - LL) x (UL - LL) points to, and
// pixel row 0 of the screen's image runs along the top edge UL -> UR.

#include <glm/vec3.hpp>
#include <optional>
#include <string>

namespace sw::stereo {

struct Screen {
  std::string name;
  glm::dvec3 lowerLeftRoom{-0.5, -0.5, 0.0};
  glm::dvec3 lowerRightRoom{0.5, -0.5, 0.0};
  glm::dvec3 upperLeftRoom{-0.5, 0.5, 0.0};

  glm::dvec3 upperRightRoom() const { return lowerRightRoom + (upperLeftRoom - lowerLeftRoom); }
  glm::dvec3 centreRoom() const { return 0.5 * (lowerRightRoom + upperLeftRoom); }
  double width() const;   // |LR - LL|, metres
  double height() const;  // |UL - LL|, metres
  // Unit vectors: along LL -> LR, along LL -> UL, and right x up (the front).
  glm::dvec3 rightRoom() const;
  glm::dvec3 upRoom() const;
  glm::dvec3 normalRoom() const;
};

Screen screenFromCorners(std::string name, const glm::dvec3& lowerLeftRoom,
                         const glm::dvec3& lowerRightRoom, const glm::dvec3& upperLeftRoom);

// A width x height rectangle centred at centreRoom, turned by heading/pitch/roll (see
// orientation.h: at 0, 0, 0 it lies in the plane z = centre.z, right +x, up +y, front +z).
Screen screenFromCentre(std::string name, const glm::dvec3& centreRoom, double width, double height,
                        double headingDeg, double pitchDeg, double rollDeg);

// Edges whose cosine of the angle between them exceeds this are not perpendicular.
inline constexpr double kPerpendicularTolerance = 1e-6;
// Edges shorter than this (metres) count as zero-length.
inline constexpr double kZeroEdge = 1e-9;

// Why the three corners do not make a rectangle (a zero-length edge, or LL->LR and LL->UL
// not perpendicular within kPerpendicularTolerance, relative), or empty when they do.
std::optional<std::string> rectangleProblem(const Screen& screen);

// Signed distance of pointRoom from the screen's plane, positive on its front side.
double signedDistanceToPlane(const Screen& screen, const glm::dvec3& pointRoom);

}  // namespace sw::stereo
