#pragma once
// Dear ImGui on one GLFW window (Debian's libimgui-dev 1.86, its GLFW and OpenGL 2 backends:
// the window's GLX context is a compatibility one, the same that draws the volume images with
// glDrawPixels, so the fixed-function backend needs no loader). Installs ImGui's GLFW input
// callbacks on the window; ImGui writes no imgui.ini.

namespace sw::tools {

class GuiContext {
 public:
  explicit GuiContext(void* glfwWindow);
  ~GuiContext();
  GuiContext(const GuiContext&) = delete;
  GuiContext& operator=(const GuiContext&) = delete;

  void beginFrame();
  // Ends the frame; draws its widgets into the current back buffer when `show`.
  void endFrame(bool show);
};

}  // namespace sw::tools
