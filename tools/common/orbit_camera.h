#pragma once
// Mouse navigation of a look-at camera (perspective or parallel, core/camera_spec.h), as
// functions of the camera alone so they are tested without a window: orbit turns the eye
// about the center, pan moves eye and center together in the view plane, zoom moves the eye
// toward the center (perspective) or shrinks the view height (parallel). The view frame is
// (right, up, back) with right = normalize(forward x up): the frame of glm::lookAt, so a
// motion to the right on screen moves the picture to the right.

#include "core/camera_spec.h"

namespace sw::tools {

// The world-space height of the view at the center's distance: 2 d tan(fovy / 2) in
// perspective, orthoHeight in parallel.
double viewHeightAtCenter(const CameraSpec& camera);

// Turns the eye about the center: by yawRad about the view's up axis (positive: the eye moves
// to the right), then by pitchRad about its right axis (positive: the eye moves up; the up
// vector turns with it, so the orbit passes over the poles). The distance is kept.
void orbit(CameraSpec& camera, double yawRad, double pitchRad);
// Moves eye and center by (dx, dy) view heights along the view's right and up axes.
void pan(CameraSpec& camera, double dx, double dy);
// Multiplies the eye's distance from the center (perspective) or the view height (parallel)
// by `factor` (> 0; below 1 comes closer). The distance stays at least 1e-3 world units.
void zoom(CameraSpec& camera, double factor);

}  // namespace sw::tools
