#pragma once
// A camera as docs/rendering-contract.md describes it, as plain data in the world frame (volume
// centred at the origin, longest edge 1 world unit). Each renderer turns it into rays or matrices
// its own way; this header carries no projection math so that the reference ray caster and the
// renderers it judges share no camera code.

#include <glm/vec3.hpp>
#include <optional>

namespace sw {

enum class Projection {
  kPerspective,  // eye, center, up, fovyDeg: glm::lookAt + glm::perspective
  kParallel,     // eye, center, up, orthoHeight: the same view frame, parallel rays
  kOffAxis,      // eye and a screen rectangle (generalized perspective projection)
};

const char* projectionName(Projection projection);

struct CameraSpec {
  Projection projection = Projection::kPerspective;
  glm::dvec3 eye{0.0, 0.0, 2.8};
  glm::dvec3 center{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fovyDeg = 30.0;
  double orthoHeight = 1.0;  // world units, parallel only
  // Off-axis screen corners in world units: lower-left, lower-right, upper-left.
  glm::dvec3 screenLL{-0.5, -0.5, 0.0};
  glm::dvec3 screenLR{0.5, -0.5, 0.0};
  glm::dvec3 screenUL{-0.5, 0.5, 0.0};
  // Distance from the eye, along the view direction, of the near plane in world units.
  // Unset: only what lies behind the eye is excluded.
  std::optional<double> near;
};

// Throws sw::Error naming the flag-level problem (non-finite values, eye == center, up
// parallel to the view direction, fovy outside (0, 180), degenerate screen, eye in the
// screen plane, negative near).
void validateCamera(const CameraSpec& camera);

}  // namespace sw
