#pragma once
// The 4x4 matrices of a CameraSpec (docs/rendering-contract.md), built camera-relative: the eye is
// the origin of the "relative" frame (relative = world - eye), so a scene far from the world origin
// (a CAVE's room frame, offsets of 1e6) loses no precision in float or double.
//   perspective: glm::lookAt + glm::perspective
//   parallel:    glm::lookAt + glm::ortho over the view height
//   off-axis:    the generalized perspective projection (Kooima) of a screen rectangle
// NDC follows OpenGL: x right, y up, z from -1 (near) to +1 (far).

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>

#include "core/camera_spec.h"

namespace sw::compositor {

struct CameraMatrices {
  glm::dvec3 eyeWorld;
  glm::dmat4 clipFromRelative;  // clip coordinates of a point given as (world - eyeWorld)
};

// Throws sw::Error for an invalid camera (core/camera_spec.h validateCamera) or an empty
// viewport.
CameraMatrices cameraMatrices(const CameraSpec& camera, int width, int height);

// The half-space of index space that may be composited, as (n, d) with n . X + d >= 0: in
// front of the near plane (docs/rendering-contract.md), and for parallel projection in front of the
// plane through the eye where parallel rays start. Unset for a perspective camera without a near
// plane: its pyramids already hold only what lies in front of the eye.
std::optional<glm::dvec4> compositeHalfSpace(const CameraSpec& camera,
                                             const glm::dmat4& relativeFromIndex);

}  // namespace sw::compositor
