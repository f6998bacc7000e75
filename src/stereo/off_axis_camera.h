#pragma once
// The sw::CameraSpec of one display pipe: the off-axis camera of docs/rendering-contract.md whose
// eye and screen corners are the room-frame eye and screen mapped into the world frame by the
// volume's placement. `sw-render --eye E --screen LL:LR:UL` with these values renders the
// pipe's image (its pixel (px, py) is the ray from the eye through
// LL + (px + 0.5)/W (LR - LL) + (1 - (py + 0.5)/H) (UL - LL)).
// The placement is a similarity, so the world-frame rectangle is still a rectangle and the
// eye stays on the same side of it.

#include <glm/vec3.hpp>

#include "core/camera_spec.h"
#include "stereo/screen.h"
#include "stereo/volume_placement.h"

namespace sw::stereo {

// Projection kOffAxis; near is left unset (only what lies behind the eye is excluded, the
// CAVE convention of docs/rendering-contract.md).
CameraSpec offAxisCamera(const Screen& screen, const glm::dvec3& eyeRoom,
                         const VolumePlacement& volume);

}  // namespace sw::stereo
