#pragma once
// The "check report" of a display configuration: what each pipe will show at one frame of
// the path, as plain data a tool prints (as text or JSON) before anything is rendered.
// Frustum values are in the room frame, metres, at a near plane 1 m from the eye; corners
// and eyes are given both in the room frame and in the world frame of docs/rendering-contract.md
// (the volume centred at the origin, longest edge 1), the latter being what `sw-render --eye E
// --screen LL:LR:UL --size WxH` takes to render that pipe's image.

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "core/camera_spec.h"
#include "stereo/display_config.h"
#include "stereo/off_axis_projection.h"

namespace sw::stereo {

struct PipeCheck {
  std::string pipe;
  std::string screen;
  Eye eye = Eye::kMono;
  int width = 1;
  int height = 1;
  int group = 0;
  std::string outputFile;
  OffAxisFrustum frustum;  // at near = 1 m, room frame
  FrustumAnglesDeg anglesDeg;
  double eyeDistance = 0.0;  // metres from the screen's plane, > 0 in front
  glm::dvec3 eyeRoom{0.0};
  CameraSpec camera;        // kOffAxis: eye, screenLL, screenLR, screenUL in the world frame
  bool seesVolume = false;  // the unit-cube bounding box meets the pipe's frustum
};

std::vector<PipeCheck> checkReport(const DisplayConfig& config, int64_t frame = 0);

// The view part of the sw-render command line for one pipe:
// "--eye X,Y,Z --screen LL:LR:UL --size WxH", numbers in shortest round-trip form.
std::string swRenderViewArguments(const PipeCheck& check);

}  // namespace sw::stereo
