#include "compositor/camera_matrices.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <string>

#include "core/error.h"

namespace sw::compositor {

namespace {
// The depth range only affects clip z, which the factorization never uses (it works on rows
// 0, 1 and 3); any positive near plane gives the same shear and warp.
constexpr double kNear = 1e-3;
constexpr double kFar = 1e3;
}  // namespace

CameraMatrices cameraMatrices(const CameraSpec& camera, int width, int height) {
  validateCamera(camera);
  // Checked here, before the aspect ratio: 0 / 16 would otherwise show up only as a
  // non-finite matrix, naming the wrong cause.
  if (width < 1 || height < 1)
    fail("view",
         "the viewport " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const glm::dvec3 origin(0.0);
  if (camera.projection == Projection::kOffAxis) {
    // Screen basis: right, up, and the normal towards the eye.
    const glm::dvec3 right = glm::normalize(camera.screenLR - camera.screenLL);
    const glm::dvec3 up = glm::normalize(camera.screenUL - camera.screenLL);
    const glm::dvec3 normal = glm::normalize(glm::cross(right, up));
    const glm::dvec3 toLL = camera.screenLL - camera.eye;
    const glm::dvec3 toLR = camera.screenLR - camera.eye;
    const glm::dvec3 toUL = camera.screenUL - camera.eye;
    const double distance = -glm::dot(toLL, normal);
    const double scale = kNear / distance;
    const double left = glm::dot(right, toLL) * scale;
    const double rightEdge = glm::dot(right, toLR) * scale;
    const double bottom = glm::dot(up, toLL) * scale;
    const double top = glm::dot(up, toUL) * scale;
    // Rows of the rotation are the screen basis: eye coordinates along right, up, normal.
    glm::dmat4 eyeFromRelative(1.0);
    for (int c = 0; c < 3; ++c) {
      eyeFromRelative[c][0] = right[c];
      eyeFromRelative[c][1] = up[c];
      eyeFromRelative[c][2] = normal[c];
    }
    return {camera.eye, glm::frustum(left, rightEdge, bottom, top, kNear, kFar) * eyeFromRelative};
  }
  const glm::dmat4 eyeFromRelative = glm::lookAt(origin, camera.center - camera.eye, camera.up);
  if (camera.projection == Projection::kPerspective) {
    return {camera.eye,
            glm::perspective(glm::radians(camera.fovyDeg), aspect, kNear, kFar) * eyeFromRelative};
  }
  const double halfHeight = camera.orthoHeight / 2.0;
  return {camera.eye, glm::ortho(-halfHeight * aspect, halfHeight * aspect, -halfHeight, halfHeight,
                                 -kFar, kFar) *
                          eyeFromRelative};
}

std::optional<glm::dvec4> compositeHalfSpace(const CameraSpec& camera,
                                             const glm::dmat4& relativeFromIndex) {
  if (camera.projection == Projection::kPerspective && !camera.near) return std::nullopt;
  if (camera.projection == Projection::kOffAxis && !camera.near) return std::nullopt;
  const glm::dvec3 forward = camera.projection == Projection::kOffAxis
                                 ? -glm::normalize(glm::cross(camera.screenLR - camera.screenLL,
                                                              camera.screenUL - camera.screenLL))
                                 : glm::normalize(camera.center - camera.eye);
  // forward . relative >= near, with relative = relativeFromIndex * X (the eye at 0).
  const glm::dvec4 row = glm::transpose(relativeFromIndex) * glm::dvec4(forward, 0.0);
  return glm::dvec4(glm::dvec3(row), row.w - camera.near.value_or(0.0));
}

}  // namespace sw::compositor
