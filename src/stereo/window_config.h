#pragma once
// The [[window]] tables of a display configuration (schema: config/README.md): on-screen
// windows that show pipes' images, each fullscreen on a monitor (named as the X server's
// RandR output names it, or numbered) or at a position and size, in one stereo mode. A pipe
// shows in one when it says output = "window" and window = "<name>"; otherwise it renders
// offscreen only. A mono window shows one pipe; every stereo mode shows exactly two, a
// left-eye and a right-eye pipe of the same size.
//
// Display geometry knows nothing of rendering: the stereo mode is a name here, and sw-display
// maps it to pipes::StereoMode.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sw::stereo {

enum class WindowStereo { kMono, kQuadBuffer, kSideBySide, kTopBottom, kAnaglyph };
const char* windowStereoName(WindowStereo stereo);  // "mono", "quad-buffer", ...
std::optional<WindowStereo> windowStereoFromName(const std::string& name);

enum class PipeOutput { kOffscreen, kWindow };

struct Window {
  std::string name;
  WindowStereo stereo = WindowStereo::kMono;
  // Fullscreen on the monitor of this name, or (name empty) of this number, 0-based; neither:
  // windowed at (x, y) on the virtual desktop.
  std::string monitor;
  int monitorNumber = -1;
  int x = 0, y = 0;
  // Windowed size in pixels; 0: the pipes' natural size (side-by-side twice the width,
  // top-bottom twice the height), so every pixel of a pipe shows as one window pixel.
  int width = 0, height = 0;
  std::vector<size_t> pipes;  // indices in DisplayConfig::pipes: mono [p], stereo [left, right]
};

inline constexpr int kMaxWindowPosition = 1 << 16;
inline constexpr int kMaxMonitorNumber = 63;

}  // namespace sw::stereo
