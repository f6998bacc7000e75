#pragma once
// WindowOutput: one on-screen window (GLFW 3 on X11, desktop OpenGL through GLX) that shows
// the finished images of one pipe (mono) or of a left and a right pipe (a stereo mode,
// pipes/stereo_mode.h). The pipes keep warping on their own EGL contexts; the window only
// draws their images, on the thread that made it (GLFW wants the main thread), so nothing of
// the warp path changes and the window shows what an offscreen pipe writes to its PNG.
//
// Drawing: each eye's image, as 8-bit rgb = quantize8(colour over the background) (the
// opaque PNG's bytes, core/image.h), goes in with glDrawPixels at pixel zoom viewport/image:
// pixel for pixel, with no sampler or shader in between, when the window has its pipes'
// natural size (tests/window compare every pixel). Decorations off, vsync on (swap interval
// 1); fullscreen on a monitor (its current video mode) or at a position and size.
//
// Errors at opening throw sw::Error naming the window, and the monitor where one is meant:
// no X display, no such monitor (the connected ones listed), no GL_STEREO visual for
// quad-buffer. draw() and swap() never throw.

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "pipes/stereo_mode.h"

namespace sw::pipes {

struct WindowSpec {
  std::string name;  // for messages and captures
  StereoMode stereo = StereoMode::kMono;
  // Fullscreen on the monitor of this name (as the X server's RandR output names it, e.g.
  // "DP-1"), or, when the name is empty, of this number in GLFW's list (0 = primary).
  std::string monitorName;
  int monitorNumber = -1;
  bool fullscreen() const { return !monitorName.empty() || monitorNumber >= 0; }
  // Windowed: the top-left corner on the virtual desktop and the size, pixels.
  int x = 0, y = 0, width = 1, height = 1;
  // A desktop viewer's window (sw-view): decorated and resizable, and draw() fills whatever
  // size the user gives it. A wall's windows (the default) are neither.
  bool desktop = false;
};

class WindowOutput {
 public:
  explicit WindowOutput(const WindowSpec& spec);
  ~WindowOutput();
  WindowOutput(const WindowOutput&) = delete;
  WindowOutput& operator=(const WindowOutput&) = delete;

  // Draws eye 0 (mono, or left) and eye 1 (right) into the back buffer(s); images of any size
  // are scaled to their viewports. Leaves the window's context current on this thread.
  void draw(const std::vector<const Image*>& eyes);
  // Shows the back buffer (waits for vertical blank where the driver does).
  void swap();
  bool closeRequested() const;
  // Another stereo mode for the next draw(); not quad-buffer, whose visual is chosen when
  // the window is made (sw-view switches between mono, side-by-side, top-bottom, anaglyph).
  void setStereo(StereoMode mode);

  // What the X server shows in the window's rectangle now (XGetImage of the root window),
  // rgb = byte / 255, alpha 1: the oracle of tests/window, independent of the GL path.
  Image captureShown() const;

  const WindowSpec& spec() const { return mSpec; }
  int x() const { return mX; }
  int y() const { return mY; }
  int width() const { return mWidth; }
  int height() const { return mHeight; }
  // "window 'desk' 2400x680 at 0,0, side-by-side, llvmpipe (...), OpenGL 4.5 ..."
  std::string description() const;
  // For SwapLock: the GLFWwindow* (as void*, so this header has no GLFW).
  void* glfwHandle() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
  WindowSpec mSpec;
  int mX = 0, mY = 0, mWidth = 0, mHeight = 0;
};

// Handles the window system's events (close buttons, exposes) for every window; call once a
// frame from the thread that made them.
void pollWindowEvents();

}  // namespace sw::pipes
