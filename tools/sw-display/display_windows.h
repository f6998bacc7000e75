#pragma once
// sw-display's on-screen windows: the config's [[window]] tables opened as pipes::WindowOutput
// (before any compositor starts, so a missing X display or monitor is the run's first and
// only error), and per frame, once FrameSync has released it, every window drawn from its
// pipes' published images and then all swapped together (pipes::SwapLock).

#include <memory>
#include <string>
#include <vector>

#include "pipes/frame_sync.h"
#include "pipes/swap_lock.h"
#include "pipes/window_output.h"
#include "stereo/display_config.h"

namespace sw::display {

class DisplayWindows {
 public:
  // Opens every window of the config (none: nothing is opened, no X display is needed).
  // Throws sw::Error prefixed with the config file.
  explicit DisplayWindows(const stereo::DisplayConfig& config);

  bool empty() const { return mWindows.empty(); }
  size_t size() const { return mWindows.size(); }
  // One line per window, and which hardware swap group is used.
  std::vector<std::string> descriptions() const;
  const std::string& hardwareSwapGroup() const;

  // Draws every window from the pipes' images of this frame, swaps all, handles events.
  // Returns the swap skew in ms. Never throws.
  double present(const pipes::FrameSync& sync);
  // True once a window's close button was pressed (the run ends after this frame).
  bool closeRequested() const;
  // Writes what each window shows to `folder`/window-<name>.png.
  void capture(const std::string& folder) const;

 private:
  const stereo::DisplayConfig& mConfig;
  std::vector<std::unique_ptr<pipes::WindowOutput>> mWindows;
  std::unique_ptr<pipes::SwapLock> mLock;
};

}  // namespace sw::display
