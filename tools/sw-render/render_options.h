#pragma once
// sw-render's command line (docs/rendering-contract.md "sw-render"), parsed and validated into
// plain settings before any work starts, so a bad flag fails in milliseconds with one line.

#include <optional>
#include <string>

#include "core/camera_spec.h"
#include "reference/ray_caster.h"
#include "volume/load_options.h"

namespace sw::tools {

enum class Renderer { kRaycast, kShearWarp };

struct RenderSettings {
  std::string volume;
  volume::LoadOptions load;
  std::string tfSpec = "ramp";  // inline points or "ramp"
  std::string tfFile;           // set instead of tfSpec by --tf-file
  CameraSpec camera;
  int width = 512;
  int height = 512;
  Renderer renderer = Renderer::kShearWarp;
  int threads = 0;
  double quality = 1.0;
  std::string interp = "bilinear";
  double earlyTermination = 0.99;
  bool opacityCorrection = true;
  bool luminance = true;  // luminance-alpha intermediate images for a one-hue TF
  reference::RayCastOptions rayCast;
  std::string out;
  std::string outFloat;
  std::string stats;
};

// Returns nullopt after printing --help. Throws sw::Error (one line) for any bad argument.
std::optional<RenderSettings> parseRenderArguments(int argc, char** argv);

}  // namespace sw::tools
