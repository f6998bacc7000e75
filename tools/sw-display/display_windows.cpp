// DisplayWindows: see display_windows.h.

#include "sw-display/display_windows.h"

#include "core/error.h"
#include "core/image_io.h"

namespace sw::display {

namespace {

pipes::StereoMode stereoModeOf(stereo::WindowStereo stereo) {
  switch (stereo) {
    case stereo::WindowStereo::kMono:
      return pipes::StereoMode::kMono;
    case stereo::WindowStereo::kQuadBuffer:
      return pipes::StereoMode::kQuadBuffer;
    case stereo::WindowStereo::kSideBySide:
      return pipes::StereoMode::kSideBySide;
    case stereo::WindowStereo::kTopBottom:
      return pipes::StereoMode::kTopBottom;
    case stereo::WindowStereo::kAnaglyph:
      return pipes::StereoMode::kAnaglyph;
  }
  return pipes::StereoMode::kMono;
}

// The window as the config gives it; a windowed one without a size gets its pipes' natural
// size (after --pipe-size), so each pipe pixel is one window pixel.
pipes::WindowSpec specOf(const stereo::Window& window, const stereo::DisplayConfig& config) {
  pipes::WindowSpec spec;
  spec.name = window.name;
  spec.stereo = stereoModeOf(window.stereo);
  spec.monitorName = window.monitor;
  spec.monitorNumber = window.monitorNumber;
  spec.x = window.x;
  spec.y = window.y;
  const stereo::Pipe& first = config.pipes[window.pipes.front()];
  pipes::naturalWindowSize(spec.stereo, first.width, first.height, spec.width, spec.height);
  if (window.width > 0) {
    spec.width = window.width;
    spec.height = window.height;
  }
  return spec;
}

}  // namespace

DisplayWindows::DisplayWindows(const stereo::DisplayConfig& config) : mConfig(config) {
  if (config.windows.empty()) return;
  std::vector<pipes::WindowOutput*> raw;
  try {
    for (const stereo::Window& window : config.windows) {
      mWindows.push_back(std::make_unique<pipes::WindowOutput>(specOf(window, config)));
      raw.push_back(mWindows.back().get());
    }
  } catch (const Error& e) {
    mWindows.clear();
    fail(config.sourcePath, e.what());
  }
  mLock = std::make_unique<pipes::SwapLock>(raw);
}

std::vector<std::string> DisplayWindows::descriptions() const {
  std::vector<std::string> lines;
  for (const auto& w : mWindows) lines.push_back(w->description());
  return lines;
}

const std::string& DisplayWindows::hardwareSwapGroup() const {
  static const std::string kNone = "absent";
  return mLock ? mLock->hardwareSwapGroup() : kNone;
}

double DisplayWindows::present(const pipes::FrameSync& sync) {
  if (mWindows.empty()) return 0.0;
  for (size_t w = 0; w < mWindows.size(); ++w) {
    std::vector<const Image*> eyes;
    for (size_t p : mConfig.windows[w].pipes) eyes.push_back(&sync.image(p));
    mWindows[w]->draw(eyes);
  }
  const double skewMs = mLock->swapAll();
  pipes::pollWindowEvents();
  return skewMs;
}

bool DisplayWindows::closeRequested() const {
  for (const auto& w : mWindows)
    if (w->closeRequested()) return true;
  return false;
}

void DisplayWindows::capture(const std::string& folder) const {
  for (const auto& w : mWindows)
    writePng(w->captureShown(), folder + "/window-" + w->spec().name + ".png");
}

}  // namespace sw::display
