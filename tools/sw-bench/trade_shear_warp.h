#pragma once
// One shear-warp setting of sw-bench trade on one view: the rotation's frames as a frame loop
// draws them (renderFrame with buffers kept across frames), through the wire's encoder and
// decoder first when the setting has a wire format (trade_knobs.h, WireFormat), and the
// median time of the warm frames. draw() is the first pass (it classifies what the view
// needs and gives the images); each timePass() times the frames once more. The caller
// interleaves the settings' timed passes, as sw-bench interleaves its renderers: this
// machine's speed drifts over minutes, and interleaving gives every setting the same drift.
//
// Time of a frame: plan + composite + warp as renderFrame measures them (classification of a
// new axis is setup, not frame time), plus, with a wire format, encoding every part's image
// (rle-window, net/codec.h) and clearing and decoding it into the display's image, as a
// compositor reply costs without the network. The images shown are warped from the decoded
// images; renderFrame's own warp of the undecoded images is counted once, as the warp.

#include <memory>
#include <vector>

#include "compositor/shear_warp_renderer.h"
#include "core/image.h"
#include "sw-bench/trade_knobs.h"
#include "sw-bench/trade_views.h"

namespace sw::bench {

struct ViewFrames {
  std::vector<Image> images;  // frame 0, 1, ... of the rotation
  double frameMs = 0.0;       // median over the timed passes
};

struct FrameLoop {
  int width = 256, height = 256;
  int frames = 4, repeats = 3;
  double stepDeg = 1.0;
  int threads = 1;
};

class ShearWarpSetting {
 public:
  // Keeps a reference to `renderer`, which must outlive this.
  ShearWarpSetting(compositor::ShearWarpRenderer& renderer, const TradeView& view,
                   const TradeKnobs& knobs, const FrameLoop& loop);
  ~ShearWarpSetting();
  ShearWarpSetting(const ShearWarpSetting&) = delete;
  ShearWarpSetting& operator=(const ShearWarpSetting&) = delete;

  std::vector<Image> draw();
  void timePass();
  double frameMs() const;  // median of the timed frames so far (0 before any)

 private:
  struct Loop;
  std::unique_ptr<Loop> mLoop;
};

// draw() and `repeats` timed passes of one setting on its own (no interleaving).
ViewFrames measureShearWarp(compositor::ShearWarpRenderer& renderer, const TradeView& view,
                            const TradeKnobs& knobs, const FrameLoop& loop);

}  // namespace sw::bench
