#pragma once
// Culling: does a screen, seen from an eye, show any part of the volume's bounding box?
// The set a pipe can draw is the infinite pyramid {eye + t (p - eye) : t >= 0, p on the
// screen rectangle} (CAVE convention: clipped at the eye, not at the screen, so a volume in
// front of a wall is drawn). The test is exact for closed convex polyhedra: the separating
// axis theorem with the box's 3 face normals, the pyramid's 4 side-face normals and the 12
// cross products of a box edge direction with a pyramid edge (the pyramid's projection on an
// axis is [eye.a, +inf) or (-inf, eye.a] or the whole line, from the signs of its edges'
// projections). Touching counts as seen.

#include <glm/vec3.hpp>

#include "stereo/screen.h"
#include "stereo/volume_placement.h"

namespace sw::stereo {

// The box is [-halfExtentsWorld, +halfExtentsWorld] in the world frame of
// docs/rendering-contract.md (default the unit cube; a volume of extent E has half-extents E / (2
// max(E))). An eye that is not strictly in front of the screen sees nothing (the pipe cannot
// render).
bool screenSeesVolume(const Screen& screen, const glm::dvec3& eyeRoom,
                      const VolumePlacement& volume,
                      const glm::dvec3& halfExtentsWorld = glm::dvec3(0.5));

// The same test in the world frame directly: an eye and the pyramid's four edge directions
// (towards LL, LR, UR, UL in order around the rectangle) against the box.
bool pyramidMeetsBox(const glm::dvec3& apexWorld, const glm::dvec3 (&edgesWorld)[4],
                     const glm::dvec3& halfExtentsWorld);

}  // namespace sw::stereo
