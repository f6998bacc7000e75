#include "stereo/volume_visibility.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "core/check.h"
#include "stereo/off_axis_camera.h"

namespace sw::stereo {

namespace {
// Relative size below which an edge's projection on an axis counts as zero: well above the
// rounding of a dot product of a cross product (a few 1e-16), far below any real slope.
constexpr double kProjectionTolerance = 1e-12;

// True when `axis` separates the box from the pyramid.
bool separates(const glm::dvec3& axis, const glm::dvec3& apex, const glm::dvec3 (&edges)[4],
               const glm::dvec3& half) {
  const double boxRadius =
      half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
  const double apexOnAxis = glm::dot(apex, axis);
  // An edge lying in a plane normal to the axis (the two edges of a side face, for that
  // face's normal) projects to zero up to rounding; a rounding error's sign must not make
  // the pyramid reach to infinity along the axis, so such edges count as zero.
  const double axisLength = glm::length(axis);
  bool reachesUp = false;
  bool reachesDown = false;
  for (const glm::dvec3& edge : edges) {
    const double along = glm::dot(edge, axis);
    const double roundingBound = kProjectionTolerance * glm::length(edge) * axisLength;
    if (along > roundingBound) reachesUp = true;
    if (along < -roundingBound) reachesDown = true;
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double pyramidLow = reachesDown ? -inf : apexOnAxis;
  const double pyramidHigh = reachesUp ? inf : apexOnAxis;
  return pyramidLow > boxRadius || pyramidHigh < -boxRadius;
}
}  // namespace

bool pyramidMeetsBox(const glm::dvec3& apexWorld, const glm::dvec3 (&edgesWorld)[4],
                     const glm::dvec3& halfExtentsWorld) {
  SW_CHECK(halfExtentsWorld.x >= 0.0 && halfExtentsWorld.y >= 0.0 && halfExtentsWorld.z >= 0.0);
  const glm::dvec3 boxAxes[3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  for (const glm::dvec3& axis : boxAxes)
    if (separates(axis, apexWorld, edgesWorld, halfExtentsWorld)) return false;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec3 sideNormal = glm::cross(edgesWorld[i], edgesWorld[(i + 1) % 4]);
    if (separates(sideNormal, apexWorld, edgesWorld, halfExtentsWorld)) return false;
  }
  for (const glm::dvec3& boxAxis : boxAxes) {
    for (const glm::dvec3& edge : edgesWorld) {
      const glm::dvec3 axis = glm::cross(boxAxis, edge);
      // A (near) zero cross product is a box axis parallel to an edge: the face normals
      // above already cover that direction.
      if (glm::dot(axis, axis) <= 1e-24 * glm::dot(edge, edge)) continue;
      if (separates(axis, apexWorld, edgesWorld, halfExtentsWorld)) return false;
    }
  }
  return true;
}

bool screenSeesVolume(const Screen& screen, const glm::dvec3& eyeRoom,
                      const VolumePlacement& volume, const glm::dvec3& halfExtentsWorld) {
  if (!(signedDistanceToPlane(screen, eyeRoom) > 0.0)) return false;
  const CameraSpec camera = offAxisCamera(screen, eyeRoom, volume);
  const glm::dvec3 upperRightWorld = camera.screenLR + (camera.screenUL - camera.screenLL);
  const glm::dvec3 edges[4] = {camera.screenLL - camera.eye, camera.screenLR - camera.eye,
                               upperRightWorld - camera.eye, camera.screenUL - camera.eye};
  return pyramidMeetsBox(camera.eye, edges, halfExtentsWorld);
}

}  // namespace sw::stereo
