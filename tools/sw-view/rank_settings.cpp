#include "sw-view/rank_settings.h"

#include <algorithm>

namespace sw::tools {

net::RenderParameters rankParameters(const RenderChoices& render, double quality, int eyes) {
  RenderChoices travelling = render;
  travelling.quality = quality;
  if (travelling.opacityCorrection == compositor::OpacityCorrection::kPerFrame)
    travelling.opacityCorrection = compositor::OpacityCorrection::kPerRay;
  net::RenderParameters parameters = travelling.renderParameters();
  parameters.pipelineDepth = std::clamp(eyes, 1, 8);
  return parameters;
}

std::vector<std::string> rankSettingNotes(const RenderChoices& render) {
  std::vector<std::string> notes;
  if (render.classification == compositor::Classification::kPreIntegrated)
    notes.push_back(
        "classification pre-integrated: in process only; the ranks composite post-classified");
  if (render.sliceSamples != 0)
    notes.push_back("slice samples " + std::to_string(render.sliceSamples) +
                    ": in process only; the ranks take one sample per slice");
  if (render.opacityCorrection == compositor::OpacityCorrection::kPerFrame)
    notes.push_back("opacity correction per frame: not on the protocol; the ranks correct per ray");
  if (!render.luminance)
    notes.push_back("luminance off: not on the protocol; the ranks choose the layout (auto)");
  return notes;
}

}  // namespace sw::tools
