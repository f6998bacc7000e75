#pragma once
// Primary rays of the reference ray caster, built from docs/rendering-contract.md's camera
// definitions directly (an orthonormal view frame and the pixel-centre rule), deliberately without
// the 4x4 matrices the renderers use, so that a matrix bug elsewhere cannot hide here. Frame: world
// (volume centred at the origin, longest edge 1). Pixel (px, py), row py from the top. Directions
// are unit length, so ray parameters t are world distances.

#include <glm/vec3.hpp>

#include "core/camera_spec.h"

namespace sw::reference {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
  double tMin;           // first t that may be composited (eye, or the near plane)
};

class ReferenceCamera {
 public:
  ReferenceCamera(const CameraSpec& camera, int width, int height);
  Ray ray(int px, int py) const;

 private:
  CameraSpec mCamera;
  double mWidth, mHeight;
  glm::dvec3 mForward, mRight, mUp;  // unit view frame (forward: towards the scene)
  double mHalfHeight = 0.0;          // tan(fovy/2) for perspective, H/2 for parallel
};

}  // namespace sw::reference
