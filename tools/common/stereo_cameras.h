#pragma once
// The two eyes' cameras of a stereo view of one look-at camera (docs/sessions.md, "Stereo"):
// in perspective, parallel-axis asymmetric frusta (off-axis cameras, core/camera_spec.h), the
// eyes eyeSeparation apart along the view's right axis and both frusta through the same
// screen rectangle, the mono view's frustum cut at the center's distance (zero parallax
// there: what lies at the center appears in the screen plane). In parallel projection, which
// has no eye point to shift, the eyes are the view turned about the center by the angle
// that two eyes eyeSeparation apart make at the center's distance.

#include <array>

#include "core/camera_spec.h"

namespace sw::tools {

// {left, right}; aspect is one eye's image width / height.
std::array<CameraSpec, 2> stereoCameras(const CameraSpec& mono, double aspect,
                                        double eyeSeparation);

}  // namespace sw::tools
