#pragma once
// Where the volume stands in the room. docs/rendering-contract.md's world frame has the volume
// centred at the origin with its longest edge 1 world unit and its voxel axes on the world axes;
// the placement puts that frame into the room (metres):
//   pointRoom  = centreRoom + size * roomFromWorldRotation * pointWorld
//   pointWorld = transpose(roomFromWorldRotation) * (pointRoom - centreRoom) / size
// so `size` is the volume's longest edge in metres, and the columns of roomFromWorldRotation
// are the world (voxel) axes as seen in the room.

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace sw::stereo {

struct VolumePlacement {
  glm::dvec3 centreRoom{0.0, 0.0, 0.0};
  double size = 1.0;                      // metres per world unit, > 0
  glm::dmat3 roomFromWorldRotation{1.0};  // orthonormal, determinant +1
};

glm::dvec3 worldFromRoom(const VolumePlacement& placement, const glm::dvec3& pointRoom);
glm::dvec3 roomFromWorld(const VolumePlacement& placement, const glm::dvec3& pointWorld);
// The same maps as 4x4 matrices acting on (x, y, z, 1).
glm::dmat4 worldFromRoomMatrix(const VolumePlacement& placement);
glm::dmat4 roomFromWorldMatrix(const VolumePlacement& placement);

}  // namespace sw::stereo
