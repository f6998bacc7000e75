#include "common/stereo_cameras.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "common/orbit_camera.h"

namespace sw::tools {

namespace {

CameraSpec offAxisEye(const CameraSpec& mono, double aspect, double offset) {
  const glm::dvec3 back = glm::normalize(mono.eye - mono.center);
  const glm::dvec3 right = glm::normalize(glm::cross(mono.up, back));
  const glm::dvec3 up = glm::cross(back, right);
  const double halfHeight = viewHeightAtCenter(mono) / 2.0;
  const double halfWidth = halfHeight * aspect;
  CameraSpec eye;
  eye.projection = Projection::kOffAxis;
  eye.eye = mono.eye + offset * right;
  eye.screenLL = mono.center - halfWidth * right - halfHeight * up;
  eye.screenLR = mono.center + halfWidth * right - halfHeight * up;
  eye.screenUL = mono.center - halfWidth * right + halfHeight * up;
  eye.near = mono.near;
  return eye;
}

}  // namespace

std::array<CameraSpec, 2> stereoCameras(const CameraSpec& mono, double aspect,
                                        double eyeSeparation) {
  if (mono.projection == Projection::kPerspective)
    return {offAxisEye(mono, aspect, -eyeSeparation / 2.0),
            offAxisEye(mono, aspect, eyeSeparation / 2.0)};
  const double distance = glm::length(mono.eye - mono.center);
  const double halfAngle = std::atan2(eyeSeparation / 2.0, distance);
  std::array<CameraSpec, 2> eyes{mono, mono};
  // The left eye sits left of the mono eye: the view turned right-to-left about up.
  orbit(eyes[0], -halfAngle, 0.0);
  orbit(eyes[1], halfAngle, 0.0);
  return eyes;
}

}  // namespace sw::tools
