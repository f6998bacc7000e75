#pragma once
// The statistics overlay of sw-view: frames drawn per second (over the last second of frames
// that rendered), the last rendered frame's stage times (plan, classification as setup,
// compositing, warp; summed over the eyes), its samples composited, its quality, and where
// compositing ran: local threads, or compositor ranks with the reply's round trip and
// decoding and each rank's times from the protocol's rank reports (net/protocol.h).

#include <deque>

#include "sw-view/view_renderer.h"

namespace sw::tools {

class StatsOverlay {
 public:
  void rendered(double nowS, const FrameCost& cost);  // a frame was rendered at nowS
  void draw(double nowS, int eyeWidth, int eyeHeight, bool moving) const;

 private:
  void drawRanks() const;

  std::deque<double> mRenderTimesS;  // the last second's
  FrameCost mLast;
};

}  // namespace sw::tools
