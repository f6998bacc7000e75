#include "stereo/screen.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <utility>

#include "core/parse.h"
#include "stereo/orientation.h"

namespace sw::stereo {

double Screen::width() const { return glm::length(lowerRightRoom - lowerLeftRoom); }
double Screen::height() const { return glm::length(upperLeftRoom - lowerLeftRoom); }
glm::dvec3 Screen::rightRoom() const { return glm::normalize(lowerRightRoom - lowerLeftRoom); }
glm::dvec3 Screen::upRoom() const { return glm::normalize(upperLeftRoom - lowerLeftRoom); }
glm::dvec3 Screen::normalRoom() const { return glm::normalize(glm::cross(rightRoom(), upRoom())); }

Screen screenFromCorners(std::string name, const glm::dvec3& lowerLeftRoom,
                         const glm::dvec3& lowerRightRoom, const glm::dvec3& upperLeftRoom) {
  return Screen{std::move(name), lowerLeftRoom, lowerRightRoom, upperLeftRoom};
}

Screen screenFromCentre(std::string name, const glm::dvec3& centreRoom, double width, double height,
                        double headingDeg, double pitchDeg, double rollDeg) {
  const glm::dmat3 roomFromScreen = rotationFromHeadingPitchRoll(headingDeg, pitchDeg, rollDeg);
  const glm::dvec3 halfRight = 0.5 * width * roomFromScreen[0];
  const glm::dvec3 halfUp = 0.5 * height * roomFromScreen[1];
  return Screen{std::move(name), centreRoom - halfRight - halfUp, centreRoom + halfRight - halfUp,
                centreRoom - halfRight + halfUp};
}

std::optional<std::string> rectangleProblem(const Screen& screen) {
  const glm::dvec3 right = screen.lowerRightRoom - screen.lowerLeftRoom;
  const glm::dvec3 up = screen.upperLeftRoom - screen.lowerLeftRoom;
  const double width = glm::length(right);
  const double height = glm::length(up);
  if (!(width > kZeroEdge))
    return std::string("the edge lower_left -> lower_right has zero length");
  if (!(height > kZeroEdge))
    return std::string("the edge lower_left -> upper_left has zero length");
  const double cosine = glm::dot(right, up) / (width * height);
  if (!(std::abs(cosine) <= kPerpendicularTolerance))
    return "the edges lower_left -> lower_right and lower_left -> upper_left are not "
           "perpendicular (cosine of their angle " +
           shortestText(cosine) + ", tolerance 1e-6): not a rectangle";
  return std::nullopt;
}

double signedDistanceToPlane(const Screen& screen, const glm::dvec3& pointRoom) {
  return glm::dot(pointRoom - screen.lowerLeftRoom, screen.normalRoom());
}

}  // namespace sw::stereo
