#include "core/camera_spec.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "core/error.h"

namespace sw {

const char* projectionName(Projection projection) {
  switch (projection) {
    case Projection::kPerspective:
      return "perspective";
    case Projection::kParallel:
      return "parallel";
    case Projection::kOffAxis:
      return "off-axis";
  }
  return "unknown";
}

namespace {
bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
}  // namespace

void validateCamera(const CameraSpec& camera) {
  if (!finite(camera.eye)) fail("--eye", "the eye position is not finite");
  if (camera.near && !(std::isfinite(*camera.near) && *camera.near >= 0.0))
    fail("--near", "the near distance must be finite and >= 0");
  if (camera.projection == Projection::kOffAxis) {
    if (!finite(camera.screenLL) || !finite(camera.screenLR) || !finite(camera.screenUL))
      fail("--screen", "a screen corner is not finite");
    const glm::dvec3 right = camera.screenLR - camera.screenLL;
    const glm::dvec3 up = camera.screenUL - camera.screenLL;
    const glm::dvec3 normal = glm::cross(right, up);
    if (glm::length(normal) <= 1e-12 * std::max(1.0, glm::dot(right, right) + glm::dot(up, up)))
      fail("--screen", "the screen corners LL:LR:UL are collinear (a degenerate rectangle)");
    if (std::abs(glm::dot(glm::normalize(right), glm::normalize(up))) > 1e-6)
      fail("--screen", "the screen edges LL->LR and LL->UL are not perpendicular");
    const double eyeDistance = glm::dot(camera.eye - camera.screenLL, glm::normalize(normal));
    if (!(eyeDistance > 0.0))
      fail("--screen",
           "the eye must be in front of the screen (on the side its normal "
           "(LR-LL) x (UL-LL) points to)");
    return;
  }
  if (!finite(camera.center) || !finite(camera.up)) fail("--center/--up", "not finite");
  const glm::dvec3 forward = camera.center - camera.eye;
  if (glm::length(forward) <= 0.0) fail("--center", "the center equals the eye");
  if (glm::length(glm::cross(glm::normalize(forward), camera.up)) <= 1e-9)
    fail("--up", "the up vector is zero or parallel to the view direction");
  if (camera.projection == Projection::kPerspective) {
    if (!(camera.fovyDeg > 0.0 && camera.fovyDeg < 180.0))
      fail("--fovy", "the field of view must lie strictly between 0 and 180 degrees");
  } else if (!(std::isfinite(camera.orthoHeight) && camera.orthoHeight > 0.0)) {
    fail("--ortho", "the view height must be finite and > 0");
  }
}

}  // namespace sw
