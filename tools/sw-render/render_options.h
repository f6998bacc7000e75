#pragma once
// sw-render's command line (docs/rendering-contract.md "sw-render"), parsed and validated into
// plain settings before any work starts, so a bad flag fails in milliseconds with one line.

#include <optional>
#include <string>

#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "core/camera_spec.h"
#include "reference/ray_caster.h"

namespace sw::tools {

enum class Renderer { kRaycast, kShearWarp };

struct RenderSettings {
  VolumeChoices volume;
  RenderChoices render;  // the shared flags (tools/common/render_flags.h)
  CameraSpec camera;
  int width = 512;
  int height = 512;
  Renderer renderer = Renderer::kShearWarp;
  reference::RayCastOptions rayCast;  // background and threads as in `render`
  std::string out;
  std::string outFloat;
  std::string stats;
};

// Returns nullopt after printing --help. Throws sw::Error (one line) for any bad argument.
std::optional<RenderSettings> parseRenderArguments(int argc, char** argv);

}  // namespace sw::tools
