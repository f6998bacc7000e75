#pragma once
// SwapLock: the software swap lock of an installation's windows. FrameSync releases a frame
// once every pipe has published its image; then every window draws its images into its back
// buffer, and only then are all windows swapped, one right after another, so no window shows
// frame f + 1 while another still shows f. The swap skew of a frame is the time from the
// return of its first buffer swap to the return of its last (0 with one window): what the
// lock leaves between the windows' flips, which vsync can stretch to a refresh period per
// window on drivers that block in every swap.
//
// Hardware swap groups: where the GLX driver offers GLX_NV_swap_group (NVIDIA Quadro/RTX
// with a Sync card, or one GPU's outputs), every window joins swap group 1 and the group is
// bound to swap barrier 1 when the driver has one, so the GPUs flip together; the software lock
// still runs. hardwareSwapGroup() says which: "absent", "used (group 1, barrier 1)" or "used
// (group 1, no barrier: ...)", and why not where joining failed.

#include <string>
#include <vector>

#include "pipes/window_output.h"

namespace sw::pipes {

class SwapLock {
 public:
  // The windows must outlive the lock. Joins the hardware swap group where there is one.
  explicit SwapLock(std::vector<WindowOutput*> windows);
  ~SwapLock();
  SwapLock(const SwapLock&) = delete;
  SwapLock& operator=(const SwapLock&) = delete;

  // Swaps every window (after all have drawn); returns the swap skew in ms. Never throws.
  double swapAll();
  const std::string& hardwareSwapGroup() const { return mHardware; }

 private:
  std::vector<WindowOutput*> mWindows;
  std::string mHardware = "absent";
  bool mJoined = false;
};

}  // namespace sw::pipes
