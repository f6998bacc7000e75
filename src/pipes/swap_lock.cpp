// SwapLock: see swap_lock.h.

#include "pipes/swap_lock.h"

#include <GLFW/glfw3.h>
#include <X11/Xlib.h>

#include <chrono>

// As in window_output.cpp: the GLFW 3.3 exports of glfw3native.h used here, declared without
// the header's Xrandr include. A GLXWindow is an XID.
extern "C" Display* glfwGetX11Display(void);
extern "C" XID glfwGetGLXWindow(GLFWwindow* window);

namespace sw::pipes {

namespace {

// GLX_NV_swap_group's entry points (Bool is int, GLXDrawable an XID).
using JoinSwapGroupNV = int (*)(Display*, XID, unsigned int);
using BindSwapBarrierNV = int (*)(Display*, unsigned int, unsigned int);
using QueryMaxSwapGroupsNV = int (*)(Display*, int, unsigned int*, unsigned int*);

constexpr unsigned int kSwapGroup = 1;
constexpr unsigned int kSwapBarrier = 1;

}  // namespace

SwapLock::SwapLock(std::vector<WindowOutput*> windows) : mWindows(std::move(windows)) {
  if (mWindows.empty()) return;
  auto* first = static_cast<GLFWwindow*>(mWindows.front()->glfwHandle());
  glfwMakeContextCurrent(first);
  // glfwExtensionSupported looks in the context's and then in GLX's extension strings.
  if (!glfwExtensionSupported("GLX_NV_swap_group")) return;
  auto join = reinterpret_cast<JoinSwapGroupNV>(glfwGetProcAddress("glXJoinSwapGroupNV"));
  auto bind = reinterpret_cast<BindSwapBarrierNV>(glfwGetProcAddress("glXBindSwapBarrierNV"));
  auto query =
      reinterpret_cast<QueryMaxSwapGroupsNV>(glfwGetProcAddress("glXQueryMaxSwapGroupsNV"));
  Display* display = glfwGetX11Display();
  if (!join || !bind || !query) {
    mHardware = "absent (GLX_NV_swap_group listed but its functions are missing)";
    return;
  }
  for (WindowOutput* w : mWindows) {
    auto* window = static_cast<GLFWwindow*>(w->glfwHandle());
    glfwMakeContextCurrent(window);
    if (!join(display, glfwGetGLXWindow(window), kSwapGroup)) {
      mHardware = "absent (glXJoinSwapGroupNV refused window '" + w->spec().name + "')";
      return;
    }
  }
  mJoined = true;
  unsigned int maxGroups = 0, maxBarriers = 0;
  query(display, DefaultScreen(display), &maxGroups, &maxBarriers);
  const bool barrier = maxBarriers > 0 && bind(display, kSwapGroup, kSwapBarrier);
  mHardware = barrier ? "used (GLX_NV_swap_group: group 1, barrier 1)"
                      : "used (GLX_NV_swap_group: group 1, no swap barrier: the driver has " +
                            std::to_string(maxBarriers) + ")";
}

SwapLock::~SwapLock() {
  if (!mJoined) return;
  auto leave = reinterpret_cast<JoinSwapGroupNV>(glfwGetProcAddress("glXJoinSwapGroupNV"));
  for (WindowOutput* w : mWindows) {
    auto* window = static_cast<GLFWwindow*>(w->glfwHandle());
    glfwMakeContextCurrent(window);
    leave(glfwGetX11Display(), glfwGetGLXWindow(window), 0);  // group 0: leave
  }
}

double SwapLock::swapAll() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point first{}, last{};
  for (size_t i = 0; i < mWindows.size(); ++i) {
    mWindows[i]->swap();
    last = Clock::now();
    if (i == 0) first = last;
  }
  return std::chrono::duration<double, std::milli>(last - first).count();
}

}  // namespace sw::pipes
