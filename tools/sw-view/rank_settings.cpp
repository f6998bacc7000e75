#include "sw-view/rank_settings.h"

#include <algorithm>

namespace sw::tools {

net::RenderParameters rankParameters(const RenderChoices& render, double quality, int eyes) {
  RenderChoices travelling = render;
  travelling.quality = quality;
  net::RenderParameters parameters = travelling.renderParameters();
  parameters.pipelineDepth = std::clamp(eyes, 1, 8);
  return parameters;
}

}  // namespace sw::tools
