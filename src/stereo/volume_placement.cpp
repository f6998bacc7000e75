#include "stereo/volume_placement.h"

#include <glm/matrix.hpp>

namespace sw::stereo {

glm::dvec3 worldFromRoom(const VolumePlacement& placement, const glm::dvec3& pointRoom) {
  return glm::transpose(placement.roomFromWorldRotation) * (pointRoom - placement.centreRoom) /
         placement.size;
}

glm::dvec3 roomFromWorld(const VolumePlacement& placement, const glm::dvec3& pointWorld) {
  return placement.centreRoom + placement.size * (placement.roomFromWorldRotation * pointWorld);
}

glm::dmat4 roomFromWorldMatrix(const VolumePlacement& placement) {
  glm::dmat4 matrix(placement.size * placement.roomFromWorldRotation);
  matrix[3] = glm::dvec4(placement.centreRoom, 1.0);
  return matrix;
}

glm::dmat4 worldFromRoomMatrix(const VolumePlacement& placement) {
  const glm::dmat3 rotation = glm::transpose(placement.roomFromWorldRotation) / placement.size;
  glm::dmat4 matrix(rotation);
  matrix[3] = glm::dvec4(-(rotation * placement.centreRoom), 1.0);
  return matrix;
}

}  // namespace sw::stereo
