#include "stereo/off_axis_projection.h"

#include <cmath>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <numbers>

#include "core/check.h"

namespace sw::stereo {

OffAxisProjection offAxisProjection(const Screen& screen, const glm::dvec3& eyeRoom, double near) {
  SW_CHECK(near > 0.0);
  const glm::dvec3 rightRoom = screen.rightRoom();
  const glm::dvec3 upRoom = screen.upRoom();
  const glm::dvec3 normalRoom = screen.normalRoom();
  const glm::dvec3 toLowerLeft = screen.lowerLeftRoom - eyeRoom;
  const glm::dvec3 toLowerRight = screen.lowerRightRoom - eyeRoom;
  const glm::dvec3 toUpperLeft = screen.upperLeftRoom - eyeRoom;

  OffAxisProjection projection;
  projection.eyeRoom = eyeRoom;
  projection.eyeDistance = -glm::dot(toLowerLeft, normalRoom);
  projection.viewFromRoomRotation = glm::transpose(glm::dmat3(rightRoom, upRoom, normalRoom));
  const double scale = near / projection.eyeDistance;
  projection.frustum.left = glm::dot(rightRoom, toLowerLeft) * scale;
  projection.frustum.right = glm::dot(rightRoom, toLowerRight) * scale;
  projection.frustum.bottom = glm::dot(upRoom, toLowerLeft) * scale;
  projection.frustum.top = glm::dot(upRoom, toUpperLeft) * scale;
  projection.frustum.near = near;
  return projection;
}

FrustumAnglesDeg frustumAnglesDeg(const OffAxisFrustum& frustum) {
  const double toDeg = 180.0 / std::numbers::pi;
  return {std::atan2(frustum.left, frustum.near) * toDeg,
          std::atan2(frustum.right, frustum.near) * toDeg,
          std::atan2(frustum.bottom, frustum.near) * toDeg,
          std::atan2(frustum.top, frustum.near) * toDeg};
}

glm::dmat4 viewFromRoom(const OffAxisProjection& projection) {
  glm::dmat4 matrix(projection.viewFromRoomRotation);
  matrix[3] = glm::dvec4(-(projection.viewFromRoomRotation * projection.eyeRoom), 1.0);
  return matrix;
}

glm::dmat4 clipFromView(const OffAxisProjection& projection, double far) {
  const OffAxisFrustum& f = projection.frustum;
  SW_CHECK(far > f.near);
  return glm::frustum(f.left, f.right, f.bottom, f.top, f.near, far);
}

}  // namespace sw::stereo
