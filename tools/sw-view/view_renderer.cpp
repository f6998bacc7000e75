#include "sw-view/view_renderer.h"

#include <utility>

namespace sw::tools {

ViewRenderer::ViewRenderer(volume::Volume volume, const volume::TransferFunction& tf, int threads)
    : mVolume(std::move(volume)), mRenderer(mVolume, tf), mThreads(threads) {}

void ViewRenderer::setTransferFunction(const volume::TransferFunction& tf) {
  mRenderer.setTransferFunction(tf);
}

FrameCost ViewRenderer::render(const std::vector<CameraSpec>& cameras, const Session& session,
                               double quality, int eyeWidth, int eyeHeight) {
  RenderChoices choices = session.render;
  choices.quality = quality;
  choices.threads = mThreads;
  const compositor::FrameSettings settings = choices.frameSettings(eyeWidth, eyeHeight);
  FrameCost cost;
  cost.quality = quality;
  for (size_t e = 0; e < cameras.size() && e < mBuffers.size(); ++e) {
    const compositor::FrameResult r =
        compositor::renderFrame(mRenderer, cameras[e], settings, mBuffers[e]);
    cost.planMs += r.planMs;
    cost.setupMs += r.setupMs;
    cost.compositeMs += r.compositeMs;
    cost.warpMs += r.warpMs;
    cost.samples += r.stats.samples;
    ++cost.eyes;
  }
  mEyes = cost.eyes;
  return cost;
}

std::vector<const Image*> ViewRenderer::images() const {
  std::vector<const Image*> out;
  for (int e = 0; e < mEyes; ++e) out.push_back(&mBuffers[static_cast<size_t>(e)].screen);
  return out;
}

}  // namespace sw::tools
