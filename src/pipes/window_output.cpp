// WindowOutput: see window_output.h.

#include "pipes/window_output.h"

#include <GLFW/glfw3.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/error.h"

// glfw3native.h with GLFW_EXPOSE_NATIVE_X11 also includes <X11/extensions/Xrandr.h>, from a
// package (libxrandr-dev) nothing else needs; this is the one function of it used here, as
// GLFW 3.3 exports it.
extern "C" Display* glfwGetX11Display(void);

namespace sw::pipes {

namespace {

// GLFW reports errors through one callback; the last message makes the thrown error's reason.
std::mutex gGlfwMutex;
std::string gLastGlfwError;
int gGlfwUsers = 0;

void rememberGlfwError(int code, const char* text) {
  const std::lock_guard<std::mutex> lock(gGlfwMutex);
  gLastGlfwError = std::string(text ? text : "") + " (error 0x" + [code] {
    char hex[16];
    std::snprintf(hex, sizeof hex, "%x", code);
    return std::string(hex);
  }() + ")";
}

std::string lastGlfwError() {
  const std::lock_guard<std::mutex> lock(gGlfwMutex);
  return gLastGlfwError.empty() ? std::string("no reason given") : gLastGlfwError;
}

// glfwInit once for every window of the process; glfwTerminate with the last one.
void acquireGlfw(const std::string& where, const std::string& instead) {
  if (gGlfwUsers > 0) {
    ++gGlfwUsers;
    return;
  }
  glfwSetErrorCallback(rememberGlfwError);
  if (glfwInit() != GLFW_TRUE) {
    const char* display = std::getenv("DISPLAY");
    const std::string which = display && *display ? "'" + std::string(display) + "'"
                                                  : std::string("(DISPLAY is not set)");
    fail(where, "cannot open the X display " + which + " (GLFW: " + lastGlfwError() +
                    "); start an X server or point DISPLAY at one, or " + instead);
  }
  gGlfwUsers = 1;
}

void releaseGlfw() {
  if (--gGlfwUsers == 0) glfwTerminate();
}

std::string monitorLine(GLFWmonitor* monitor, int number) {
  const GLFWvidmode* mode = glfwGetVideoMode(monitor);
  int x = 0, y = 0;
  glfwGetMonitorPos(monitor, &x, &y);
  const char* name = glfwGetMonitorName(monitor);
  return std::to_string(number) + " '" + (name ? name : "") + "' " +
         (mode ? std::to_string(mode->width) + "x" + std::to_string(mode->height) : "?") + " at " +
         std::to_string(x) + "," + std::to_string(y);
}

std::string monitorList() {
  int count = 0;
  GLFWmonitor** monitors = glfwGetMonitors(&count);
  std::string list;
  for (int i = 0; i < count; ++i) list += (i ? ", " : "") + monitorLine(monitors[i], i);
  return count ? list : "none";
}

// The fullscreen monitor a spec names; throws naming the monitor and listing the connected.
GLFWmonitor* findMonitor(const WindowSpec& spec, const std::string& where) {
  int count = 0;
  GLFWmonitor** monitors = glfwGetMonitors(&count);
  for (int i = 0; i < count; ++i) {
    const char* name = glfwGetMonitorName(monitors[i]);
    if (spec.monitorName.empty() ? i == spec.monitorNumber : spec.monitorName == (name ? name : ""))
      return monitors[i];
  }
  const std::string wanted = spec.monitorName.empty()
                                 ? "number " + std::to_string(spec.monitorNumber)
                                 : "'" + spec.monitorName + "'";
  fail(where, "monitor " + wanted + " not found; connected monitors: " + monitorList() +
                  " (names as the X server's RandR outputs, `xrandr --listmonitors`)");
}

// The monitor a windowed window's top-left corner lies on, for messages.
std::string monitorNameAt(int x, int y) {
  int count = 0;
  GLFWmonitor** monitors = glfwGetMonitors(&count);
  for (int i = 0; i < count; ++i) {
    const GLFWvidmode* mode = glfwGetVideoMode(monitors[i]);
    int mx = 0, my = 0;
    glfwGetMonitorPos(monitors[i], &mx, &my);
    if (mode && x >= mx && y >= my && x < mx + mode->width && y < my + mode->height) {
      const char* name = glfwGetMonitorName(monitors[i]);
      return name ? name : "";
    }
  }
  const char* primary = count ? glfwGetMonitorName(monitors[0]) : nullptr;
  return primary ? primary : "none";
}

void setWindowHints(const WindowSpec& spec, const GLFWvidmode* mode) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_DECORATED, spec.desktop ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_RESIZABLE, spec.desktop ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);       // placed first, then shown
  glfwWindowHint(GLFW_AUTO_ICONIFY, GLFW_FALSE);  // a wall's windows stay when focus moves
  glfwWindowHint(GLFW_STEREO, spec.stereo == StereoMode::kQuadBuffer ? GLFW_TRUE : GLFW_FALSE);
  if (mode) {
    glfwWindowHint(GLFW_RED_BITS, mode->redBits);
    glfwWindowHint(GLFW_GREEN_BITS, mode->greenBits);
    glfwWindowHint(GLFW_BLUE_BITS, mode->blueBits);
    glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
  }
}

int channelShift(unsigned long mask) {
  int shift = 0;
  while (mask && !(mask & 1)) {
    mask >>= 1;
    ++shift;
  }
  return shift;
}

}  // namespace

struct WindowOutput::Impl {
  GLFWwindow* window = nullptr;
  std::string glDescription;
  std::string placement;
  void (*windowPos2i)(GLint, GLint) = nullptr;
  std::vector<uint8_t> bytes;  // one eye's rows, bottom row first, as glDrawPixels reads them
};

namespace {

// Creates the window and its context; throws naming the window (and the monitor for quad-buffer).
GLFWwindow* createWindow(const WindowSpec& spec, GLFWmonitor* monitor, int width, int height,
                         const std::string& where, const std::string& monitorName) {
  setWindowHints(spec, monitor ? glfwGetVideoMode(monitor) : nullptr);
  GLFWwindow* window = glfwCreateWindow(width, height, spec.name.c_str(), monitor, nullptr);
  if (window) return window;
  if (spec.stereo == StereoMode::kQuadBuffer)
    fail(where, "quad-buffer stereo needs a GL_STEREO visual, and the GL driver of monitor '" +
                    monitorName + "' offers none (GLFW: " + lastGlfwError() +
                    "); enable stereo in the driver (NVIDIA: Option \"Stereo\" in xorg.conf) "
                    "or use stereo = \"side-by-side\", \"top-bottom\" or \"anaglyph\"");
  fail(where, "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                  " OpenGL window (GLFW: " + lastGlfwError() + ")");
}

}  // namespace

WindowOutput::WindowOutput(const WindowSpec& spec) : mImpl(std::make_unique<Impl>()), mSpec(spec) {
  const std::string where = "window '" + spec.name + "'";
  acquireGlfw(where, spec.desktop ? "render without a window (sw-render --session)"
                                  : "give its pipes output = \"offscreen\"");
  try {
    GLFWmonitor* monitor = spec.fullscreen() ? findMonitor(spec, where) : nullptr;
    mX = spec.x;
    mY = spec.y;
    mWidth = spec.width;
    mHeight = spec.height;
    std::string monitorName;
    if (monitor) {
      const GLFWvidmode* mode = glfwGetVideoMode(monitor);
      glfwGetMonitorPos(monitor, &mX, &mY);
      mWidth = mode->width;
      mHeight = mode->height;
      monitorName = glfwGetMonitorName(monitor);
      mImpl->placement = "fullscreen on monitor '" + monitorName + "'";
    } else {
      monitorName = monitorNameAt(mX, mY);
      mImpl->placement = "windowed on monitor '" + monitorName + "'";
    }
    mImpl->window = createWindow(spec, monitor, mWidth, mHeight, where, monitorName);
    if (!monitor) glfwSetWindowPos(mImpl->window, mX, mY);
    glfwShowWindow(mImpl->window);
    glfwMakeContextCurrent(mImpl->window);
    glfwSwapInterval(1);
    mImpl->windowPos2i =
        reinterpret_cast<void (*)(GLint, GLint)>(glfwGetProcAddress("glWindowPos2i"));
    if (!mImpl->windowPos2i) fail(where, "the OpenGL driver lacks glWindowPos2i (OpenGL 1.4)");
    mImpl->glDescription = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) +
                           ", OpenGL " + reinterpret_cast<const char*>(glGetString(GL_VERSION));
  } catch (...) {
    if (mImpl->window) glfwDestroyWindow(mImpl->window);
    releaseGlfw();
    throw;
  }
}

WindowOutput::~WindowOutput() {
  glfwDestroyWindow(mImpl->window);
  releaseGlfw();
}

void WindowOutput::draw(const std::vector<const Image*>& eyes) {
  glfwMakeContextCurrent(mImpl->window);
  if (mSpec.desktop) glfwGetFramebufferSize(mImpl->window, &mWidth, &mHeight);
  const bool quad = mSpec.stereo == StereoMode::kQuadBuffer;
  glDrawBuffer(GL_BACK);  // both back buffers of a stereo visual
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glViewport(0, 0, mWidth, mHeight);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const std::vector<EyeTarget> targets = eyeTargets(mSpec.stereo, mWidth, mHeight);
  for (size_t e = 0; e < targets.size() && e < eyes.size(); ++e) {
    const Image* image = eyes[e];
    if (!image || image->width() <= 0 || image->height() <= 0) continue;
    const EyeTarget& t = targets[e];
    std::vector<uint8_t>& bytes = mImpl->bytes;
    bytes.resize(static_cast<size_t>(image->width()) * static_cast<size_t>(image->height()) * 4);
    for (int y = 0; y < image->height(); ++y) {
      uint8_t* row = bytes.data() + static_cast<size_t>(image->height() - 1 - y) *
                                        static_cast<size_t>(image->width()) * 4;
      for (int x = 0; x < image->width(); ++x) {
        const auto& p = image->at(x, y);
        row[4 * x + 0] = quantize8(static_cast<double>(p.r));
        row[4 * x + 1] = quantize8(static_cast<double>(p.g));
        row[4 * x + 2] = quantize8(static_cast<double>(p.b));
        row[4 * x + 3] = 255;
      }
    }
    glDrawBuffer(quad ? (t.rightBuffer ? GL_BACK_RIGHT : GL_BACK_LEFT) : GL_BACK);
    glColorMask(t.red, t.green, t.blue, GL_TRUE);
    glPixelZoom(static_cast<float>(t.width) / static_cast<float>(image->width()),
                static_cast<float>(t.height) / static_cast<float>(image->height()));
    mImpl->windowPos2i(t.x, t.y);
    glDrawPixels(image->width(), image->height(), GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  }
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glPixelZoom(1.0f, 1.0f);
  glDrawBuffer(GL_BACK);
  glFlush();
}

void WindowOutput::swap() { glfwSwapBuffers(mImpl->window); }

void WindowOutput::setStereo(StereoMode mode) {
  SW_CHECK(mode != StereoMode::kQuadBuffer && mSpec.stereo != StereoMode::kQuadBuffer);
  mSpec.stereo = mode;
}

bool WindowOutput::closeRequested() const { return glfwWindowShouldClose(mImpl->window); }

Image WindowOutput::captureShown() const {
  Display* display = glfwGetX11Display();
  const Window root = DefaultRootWindow(display);
  XWindowAttributes screen{};
  XGetWindowAttributes(display, root, &screen);
  // XGetImage outside the screen is an X protocol error, which ends the process.
  if (mX < 0 || mY < 0 || mX + mWidth > screen.width || mY + mHeight > screen.height)
    fail("window '" + mSpec.name + "'", "cannot capture it: it lies partly outside the X screen (" +
                                            std::to_string(screen.width) + "x" +
                                            std::to_string(screen.height) + ")");
  XSync(display, False);
  XImage* shot = XGetImage(display, root, mX, mY, static_cast<unsigned>(mWidth),
                           static_cast<unsigned>(mHeight), AllPlanes, ZPixmap);
  if (!shot) fail("window '" + mSpec.name + "'", "XGetImage returned nothing");
  const int shifts[3] = {channelShift(shot->red_mask), channelShift(shot->green_mask),
                         channelShift(shot->blue_mask)};
  const unsigned long masks[3] = {shot->red_mask, shot->green_mask, shot->blue_mask};
  Image out(mWidth, mHeight);
  for (int y = 0; y < mHeight; ++y)
    for (int x = 0; x < mWidth; ++x) {
      const unsigned long pixel = XGetPixel(shot, x, y);
      float channel[3];
      for (int c = 0; c < 3; ++c)
        channel[c] = static_cast<float>((pixel & masks[c]) >> shifts[c]) /
                     static_cast<float>(masks[c] >> shifts[c]);
      out.at(x, y) = {channel[0], channel[1], channel[2], 1.0f};
    }
  XDestroyImage(shot);
  return out;
}

std::string WindowOutput::description() const {
  return "window '" + mSpec.name + "' " + std::to_string(mWidth) + "x" + std::to_string(mHeight) +
         " at " + std::to_string(mX) + "," + std::to_string(mY) + ", " + mImpl->placement + ", " +
         stereoModeName(mSpec.stereo) + ", " + mImpl->glDescription;
}

void* WindowOutput::glfwHandle() const { return mImpl->window; }

void pollWindowEvents() {
  if (gGlfwUsers > 0) glfwPollEvents();
}

}  // namespace sw::pipes
