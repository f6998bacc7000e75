#pragma once
// The mouse on the volume (where no panel has it, ImGui's WantCaptureMouse): left drag
// orbits, middle drag or shift + left drag pans, the wheel zooms (common/orbit_camera.h).
// Scales: a drag across the window's height turns the view by pi, or pans by one view height
// (the picture follows the pointer); one wheel step zooms by 10%.

#include "core/camera_spec.h"

namespace sw::tools {

// Applies this frame's pointer input (ImGui's IO) to the camera; true when it moved.
bool navigate(CameraSpec& camera);

}  // namespace sw::tools
