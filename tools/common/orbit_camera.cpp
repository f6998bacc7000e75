#include "common/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/check.h"

namespace sw::tools {

namespace {

constexpr double kMinDistance = 1e-3;

struct ViewFrame {
  glm::dvec3 right, up, back;  // orthonormal; back points from the center to the eye
};

ViewFrame viewFrame(const CameraSpec& camera) {
  ViewFrame f;
  f.back = glm::normalize(camera.eye - camera.center);
  f.right = glm::normalize(glm::cross(camera.up, f.back));
  f.up = glm::cross(f.back, f.right);
  return f;
}

glm::dvec3 rotated(const glm::dvec3& v, const glm::dvec3& axis, double angleRad) {
  return glm::dvec3(glm::rotate(glm::dmat4(1.0), angleRad, axis) * glm::dvec4(v, 0.0));
}

}  // namespace

double viewHeightAtCenter(const CameraSpec& camera) {
  if (camera.projection == Projection::kParallel) return camera.orthoHeight;
  const double distance = glm::length(camera.eye - camera.center);
  return 2.0 * distance * std::tan(glm::radians(camera.fovyDeg) / 2.0);
}

void orbit(CameraSpec& camera, double yawRad, double pitchRad) {
  SW_CHECK(camera.projection != Projection::kOffAxis);
  const ViewFrame f = viewFrame(camera);
  glm::dvec3 offset = camera.eye - camera.center;
  offset = rotated(offset, f.up, yawRad);
  const glm::dvec3 right = rotated(f.right, f.up, yawRad);
  // A positive angle about `right` would lower the eye; pitch raises it.
  offset = rotated(offset, right, -pitchRad);
  camera.up = rotated(f.up, right, -pitchRad);
  camera.eye = camera.center + offset;
}

void pan(CameraSpec& camera, double dx, double dy) {
  SW_CHECK(camera.projection != Projection::kOffAxis);
  const ViewFrame f = viewFrame(camera);
  const double height = viewHeightAtCenter(camera);
  const glm::dvec3 shift = height * (dx * f.right + dy * f.up);
  camera.eye += shift;
  camera.center += shift;
}

void zoom(CameraSpec& camera, double factor) {
  SW_CHECK(factor > 0.0);
  if (camera.projection == Projection::kParallel) {
    camera.orthoHeight *= factor;
    return;
  }
  const glm::dvec3 offset = camera.eye - camera.center;
  const double distance = std::max(kMinDistance, glm::length(offset) * factor);
  camera.eye = camera.center + glm::normalize(offset) * distance;
}

}  // namespace sw::tools
