#pragma once
// Generalized perspective projection of one screen seen from one eye: R. Kooima,
// "Generalized Perspective Projection" (2008). The view frame has its origin at the eye and
// its axes along the screen's right, up and normal vectors (it looks along -normal); in it
// the screen is an axis-aligned rectangle at distance `eyeDistance`, and the frustum through
// it is glm::frustum(left, right, bottom, top, near, far) with
//   left = (right . (LL - eye)) near / d     right = (right . (LR - eye)) near / d
//   bottom = (up . (LL - eye)) near / d      top = (up . (UL - eye)) near / d.
// Everything is in the frame the screen and eye are given in (the room, metres); the same
// formulas hold in any frame related to it by a rotation, translation and uniform scale
// (the world frame of docs/rendering-contract.md), with `near` scaled alike.

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "stereo/screen.h"

namespace sw::stereo {

struct OffAxisFrustum {
  double left = 0.0;  // x of the frustum's sides at the near plane, view frame
  double right = 0.0;
  double bottom = 0.0;
  double top = 0.0;
  double near = 1.0;
};

// The frustum's half-angles, degrees, signed like the sides (left and bottom usually < 0).
struct FrustumAnglesDeg {
  double left = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  double top = 0.0;
};

struct OffAxisProjection {
  OffAxisFrustum frustum;
  // Signed distance of the eye from the screen's plane along its normal; the frustum is
  // meaningful only when it is > 0 (the eye in front of the screen).
  double eyeDistance = 0.0;
  glm::dmat3 viewFromRoomRotation{1.0};  // rows: the screen's right, up, normal
  glm::dvec3 eyeRoom{0.0, 0.0, 0.0};

  bool eyeInFront() const { return eyeDistance > 0.0; }
};

// Requires near > 0. Does not throw: an eye behind or in the screen's plane gives
// eyeDistance <= 0 and frustum values that are not to be used.
OffAxisProjection offAxisProjection(const Screen& screen, const glm::dvec3& eyeRoom, double near);

FrustumAnglesDeg frustumAnglesDeg(const OffAxisFrustum& frustum);

// viewFromRoom = rotation(right, up, normal)^T * translate(-eye).
glm::dmat4 viewFromRoom(const OffAxisProjection& projection);
// glm::frustum(left, right, bottom, top, near, far): OpenGL clip space, depth in [-1, 1].
glm::dmat4 clipFromView(const OffAxisProjection& projection, double far);

}  // namespace sw::stereo
