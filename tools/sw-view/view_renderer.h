#pragma once
// ViewRenderer: the in-process shear-warp renderer behind sw-view's window, the same path as
// sw-render's (compositor/frame_renderer.h with the CPU warp, on local threads), one image per
// eye. It owns the loaded volume and the renderer; a new transfer function rebuilds the
// classified volume lazily (ShearWarpRenderer::setTransferFunction).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/session_file.h"
#include "compositor/frame_renderer.h"
#include "compositor/parallel_compositor.h"
#include "compositor/shear_warp_renderer.h"
#include "core/image.h"
#include "volume/volume.h"

namespace sw::tools {

// What the last frame cost, summed over its eyes, for the statistics overlay. On compositor
// ranks (rank_compositing.h), setup and compositing are the slowest rank's, plan the group
// root's, and the frame is the round trip, the decoding and the warp here.
struct FrameCost {
  double planMs = 0.0, setupMs = 0.0, compositeMs = 0.0, warpMs = 0.0;
  int64_t samples = 0;
  double quality = 0.0;
  int eyes = 0;
  std::vector<compositor::RankReport> ranks;  // per rank, summed over the eyes; empty: threads
  double roundTripMs = 0.0, decodeMs = 0.0;
  uint64_t replyBytes = 0;
  std::string where;  // the ranks (RankCompositing::description); empty: local threads
  double totalMs() const {
    return ranks.empty() ? planMs + setupMs + compositeMs + warpMs
                         : roundTripMs + decodeMs + warpMs;
  }
};

class ViewRenderer {
 public:
  ViewRenderer(volume::Volume volume, const volume::TransferFunction& tf, int threads);

  void setTransferFunction(const volume::TransferFunction& tf);
  // Renders one image per camera (mono: one; stereo: left, right), each eyeWidth x eyeHeight,
  // with the session's settings at `quality`. Throws sw::Error for a camera the renderer
  // refuses (as sw-render would); the caller keeps the previous images then.
  FrameCost render(const std::vector<CameraSpec>& cameras, const Session& session, double quality,
                   int eyeWidth, int eyeHeight);

  std::vector<const Image*> images() const;
  const volume::Volume& volume() const { return mVolume; }

 private:
  volume::Volume mVolume;
  compositor::ShearWarpRenderer mRenderer;
  std::array<compositor::FrameBuffers, 2> mBuffers;
  int mEyes = 0;
  int mThreads = 0;
};

}  // namespace sw::tools
