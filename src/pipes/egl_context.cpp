#include "pipes/egl_context.h"

// No X11 types in eglplatform.h: a headless pipe never opens a window system display.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>

#include "core/error.h"

namespace sw::pipes {

struct EglContext::Handles {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  // EGL_NO_SURFACE when surfaceless
};

namespace {

// Whether a space-separated extension list names `word` exactly.
bool hasWord(const char* list, std::string_view word) {
  if (list == nullptr) return false;
  const std::string_view all(list);
  for (size_t start = 0; start < all.size();) {
    const size_t end = std::min(all.find(' ', start), all.size());
    if (all.substr(start, end - start) == word) return true;
    start = end + 1;
  }
  return false;
}

std::string eglFailure(const char* call) {
  return std::string(call) + ": " + eglErrorName(eglGetError());
}

// eglInitialize acts on the display, which EGL hands out once per platform and native
// display: every context of the process on the same device shares it (initialising it again
// is a no-op). It is never terminated: one eglTerminate would end every other pipe's
// contexts on it, and initialising it again costs a driver load; the driver cleans up at exit.
bool initializeDisplay(EGLDisplay display, std::string* error) {
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor)) return true;
  *error = eglFailure("eglInitialize");
  return false;
}

// What the calling thread has current, restored on request.
struct SavedCurrent {
  EGLDisplay display = eglGetCurrentDisplay();
  EGLContext context = eglGetCurrentContext();
  EGLSurface draw = eglGetCurrentSurface(EGL_DRAW);
  EGLSurface read = eglGetCurrentSurface(EGL_READ);
  EGLenum api = eglQueryAPI();

  // `ours`: the display of the context made current since; releasing needs a display.
  void restore(EGLDisplay ours) const noexcept {
    if (context == EGL_NO_CONTEXT)
      eglMakeCurrent(ours, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    else
      eglMakeCurrent(display, draw, read, context);
    eglBindAPI(api);
  }
};

struct ClientEgl {
  const char* extensions = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;
  PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString = nullptr;
};

template <class Function>
Function procAddress(const char* name) {
  return reinterpret_cast<Function>(eglGetProcAddress(name));
}

ClientEgl clientEgl() {
  ClientEgl egl;
  // Client extensions (EGL 1.5 or EGL_EXT_client_extensions); NULL, with EGL_BAD_DISPLAY,
  // from an EGL without them.
  egl.extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (egl.extensions == nullptr) {
    eglGetError();
    return egl;
  }
  if (hasWord(egl.extensions, "EGL_EXT_platform_base"))
    egl.getPlatformDisplay =
        procAddress<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (hasWord(egl.extensions, "EGL_EXT_device_enumeration") ||
      hasWord(egl.extensions, "EGL_EXT_device_base"))
    egl.queryDevices = procAddress<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  if (hasWord(egl.extensions, "EGL_EXT_device_query") ||
      hasWord(egl.extensions, "EGL_EXT_device_base"))
    egl.queryDeviceString = procAddress<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  return egl;
}

struct GlInfo {
  std::string vendor, renderer, version;
  std::vector<std::string> extensions;
  int maxTextureSize = 0;
};

std::string glString(GLenum name) {
  const GLubyte* value = glGetString(name);
  return value == nullptr ? std::string("(unknown)")
                          : std::string(reinterpret_cast<const char*>(value));
}

// A GLES 3 context with the surface it is made current with, on an opened display.
struct Opened {
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
  std::string eglVersion;
  GlInfo gl;
};

std::optional<Opened> openContext(EGLDisplay display, const EglOptions& options,
                                  std::string* error) {
  if (!initializeDisplay(display, error)) return std::nullopt;
  // Binding the API and making the new context current both change the calling thread's
  // state; every exit puts back what it had.
  const SavedCurrent saved;
  Opened opened;
  const auto failWith = [&](std::string why) -> std::optional<Opened> {
    *error = std::move(why);
    saved.restore(display);
    if (opened.surface != EGL_NO_SURFACE) eglDestroySurface(display, opened.surface);
    if (opened.context != EGL_NO_CONTEXT) eglDestroyContext(display, opened.context);
    return std::nullopt;
  };
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  const char* version = eglQueryString(display, EGL_VERSION);
  opened.eglVersion = std::string("EGL ") + (version ? version : "?") + " (" +
                      (vendor ? vendor : "unknown vendor") + ")";
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  int major = 0, minor = 0;
  if (version == nullptr || std::sscanf(version, "%d.%d", &major, &minor) != 2) major = minor = 0;
  const bool egl15 = major > 1 || (major == 1 && minor >= 5);
  // EGL_OPENGL_ES3_BIT is EGL 1.5 or EGL_KHR_create_context; older displays only know the
  // ES 2 bit, and their ES 2 configs create ES 3 contexts where the driver has them.
  const EGLint renderable = (egl15 || hasWord(extensions, "EGL_KHR_create_context"))
                                ? EGL_OPENGL_ES3_BIT
                                : EGL_OPENGL_ES2_BIT;
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return failWith(eglFailure("eglBindAPI(EGL_OPENGL_ES_API)"));
  // An RGBA8 pbuffer-capable config: the pbuffer is the fallback surface; the pipe renders
  // into its own framebuffer objects, whose formats do not depend on the config.
  const EGLint configAttributes[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     renderable,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_ALPHA_SIZE,
                                     8,
                                     EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, configAttributes, &config, 1, &configs))
    return failWith(eglFailure("eglChooseConfig"));
  if (configs < 1) return failWith("eglChooseConfig: no RGBA8 pbuffer config for OpenGL ES 3");
  const EGLint contextAttributes[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
  opened.context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
  if (opened.context == EGL_NO_CONTEXT) return failWith(eglFailure("eglCreateContext"));
  if (options.pbuffer || !hasWord(extensions, "EGL_KHR_surfaceless_context")) {
    const EGLint pbufferAttributes[] = {EGL_WIDTH, std::max(1, options.width), EGL_HEIGHT,
                                        std::max(1, options.height), EGL_NONE};
    opened.surface = eglCreatePbufferSurface(display, config, pbufferAttributes);
    if (opened.surface == EGL_NO_SURFACE) return failWith(eglFailure("eglCreatePbufferSurface"));
  }
  if (!eglMakeCurrent(display, opened.surface, opened.surface, opened.context))
    return failWith(eglFailure("eglMakeCurrent"));
  opened.gl.vendor = glString(GL_VENDOR);
  opened.gl.renderer = glString(GL_RENDERER);
  opened.gl.version = glString(GL_VERSION);
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const GLubyte* name = glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
    if (name != nullptr) opened.gl.extensions.emplace_back(reinterpret_cast<const char*>(name));
  }
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &opened.gl.maxTextureSize);
  if (opened.gl.version.rfind("OpenGL ES 3", 0) != 0)
    return failWith("eglCreateContext: asked for OpenGL ES 3, got \"" + opened.gl.version + "\"");
  saved.restore(display);
  return opened;
}

std::string deviceName(const ClientEgl& egl, EGLDeviceEXT device) {
  if (egl.queryDeviceString == nullptr) return "";
  const char* extensions = egl.queryDeviceString(device, EGL_EXTENSIONS);
  if (extensions == nullptr) eglGetError();
  if (hasWord(extensions, "EGL_EXT_device_drm")) {
    if (const char* file = egl.queryDeviceString(device, EGL_DRM_DEVICE_FILE_EXT)) return file;
    eglGetError();
  }
  if (hasWord(extensions, "EGL_EXT_device_drm_render_node")) {
    if (const char* file = egl.queryDeviceString(device, EGL_DRM_RENDER_NODE_FILE_EXT)) return file;
    eglGetError();
  }
  if (hasWord(extensions, "EGL_MESA_device_software")) return "Mesa software device";
  return "";
}

bool isSoftwareDevice(const ClientEgl& egl, EGLDeviceEXT device) {
  if (egl.queryDeviceString == nullptr) return false;
  const char* extensions = egl.queryDeviceString(device, EGL_EXTENSIONS);
  if (extensions == nullptr) eglGetError();
  return hasWord(extensions, "EGL_MESA_device_software");
}

// A context opened on some platform's display, and what names it.
struct Found {
  EGLDisplay display = EGL_NO_DISPLAY;
  Opened opened;
  EglPlatform platform = EglPlatform::kAuto;
  int device = -1;
  std::string label;  // "EGL device 0 of 2 (/dev/dri/card0)", "EGL surfaceless"
};

// The devices eglQueryDevicesEXT lists (empty, with the failure in `attempts`, when it fails).
std::vector<EGLDeviceEXT> listDevices(const ClientEgl& egl, std::vector<std::string>& attempts) {
  EGLint count = 0;
  if (!egl.queryDevices(0, nullptr, &count)) {
    attempts.push_back("device platform: " + eglFailure("eglQueryDevicesEXT"));
    return {};
  }
  std::vector<EGLDeviceEXT> devices(static_cast<size_t>(std::max(0, count)));
  if (count > 0 && !egl.queryDevices(count, devices.data(), &count)) {
    attempts.push_back("device platform: " + eglFailure("eglQueryDevicesEXT"));
    return {};
  }
  devices.resize(static_cast<size_t>(std::max(0, count)));
  return devices;
}

// The devices to try, in order: the one asked for, else every device, hardware first
// (glvnd lists every vendor's devices, and Mesa's software device can come before a GPU).
std::vector<int> deviceOrder(const ClientEgl& egl, const std::vector<EGLDeviceEXT>& devices,
                             const EglOptions& options, std::vector<std::string>& attempts) {
  const int count = static_cast<int>(devices.size());
  std::vector<int> order;
  if (options.deviceIndex >= 0) {
    if (options.deviceIndex < count)
      order.push_back(options.deviceIndex);
    else
      attempts.push_back("device platform: device " + std::to_string(options.deviceIndex) +
                         " asked for, " + std::to_string(count) + " listed");
    return order;
  }
  for (int d = 0; d < count; ++d) order.push_back(d);
  std::stable_partition(order.begin(), order.end(), [&](int d) {
    return !isSoftwareDevice(egl, devices[static_cast<size_t>(d)]);
  });
  if (count == 0) attempts.push_back("device platform: eglQueryDevicesEXT lists no device");
  return order;
}

// The first device (in deviceOrder) on which a context opens; every failure is appended to
// `attempts`.
std::optional<Found> tryDevicePlatform(const ClientEgl& egl, const EglOptions& options,
                                       std::vector<std::string>& attempts) {
  if (egl.getPlatformDisplay == nullptr || egl.queryDevices == nullptr ||
      !hasWord(egl.extensions, "EGL_EXT_platform_device")) {
    attempts.push_back(
        "device platform: not offered (needs the client extensions EGL_EXT_platform_base, "
        "EGL_EXT_platform_device and EGL_EXT_device_enumeration)");
    return std::nullopt;
  }
  const std::vector<EGLDeviceEXT> devices = listDevices(egl, attempts);
  const int count = static_cast<int>(devices.size());
  for (const int d : deviceOrder(egl, devices, options, attempts)) {
    const EGLDeviceEXT device = devices[static_cast<size_t>(d)];
    const std::string name = deviceName(egl, device);
    const std::string label = "EGL device " + std::to_string(d) + " of " + std::to_string(count) +
                              (name.empty() ? "" : " (" + name + ")");
    const EGLDisplay display = egl.getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
    if (display == EGL_NO_DISPLAY) {
      attempts.push_back(label + ": " + eglFailure("eglGetPlatformDisplayEXT"));
      continue;
    }
    std::string error;
    if (std::optional<Opened> opened = openContext(display, options, &error))
      return Found{display, std::move(*opened), EglPlatform::kDevice, d, label};
    attempts.push_back(label + ": " + error);
  }
  return std::nullopt;
}

// A context on Mesa's surfaceless platform, or nullopt with the failure in `attempts`.
std::optional<Found> trySurfacelessPlatform(const ClientEgl& egl, const EglOptions& options,
                                            std::vector<std::string>& attempts) {
  if (egl.getPlatformDisplay == nullptr ||
      !hasWord(egl.extensions, "EGL_MESA_platform_surfaceless")) {
    attempts.push_back(
        "surfaceless platform: not offered (needs the client extensions "
        "EGL_EXT_platform_base and EGL_MESA_platform_surfaceless)");
    return std::nullopt;
  }
  const EGLDisplay display =
      egl.getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    attempts.push_back("surfaceless platform: " + eglFailure("eglGetPlatformDisplayEXT"));
    return std::nullopt;
  }
  std::string error;
  if (std::optional<Opened> opened = openContext(display, options, &error))
    return Found{display, std::move(*opened), EglPlatform::kSurfaceless, -1, "EGL surfaceless"};
  attempts.push_back("surfaceless platform: " + error);
  return std::nullopt;
}

bool disabledByEnvironment() {
  const char* value = std::getenv(EglContext::kDisableEnvironment);
  return value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0;
}

}  // namespace

const char* eglPlatformName(EglPlatform platform) {
  switch (platform) {
    case EglPlatform::kAuto:
      return "auto";
    case EglPlatform::kDevice:
      return "device";
    case EglPlatform::kSurfaceless:
      return "surfaceless";
  }
  return "?";
}

EglContext::EglContext() : mHandles(std::make_unique<Handles>()) {}

std::unique_ptr<EglContext> EglContext::tryCreate(const EglOptions& options, std::string* reason) {
  std::string ignored;
  std::string& why = reason ? *reason : ignored;
  why.clear();
  if (disabledByEnvironment()) {
    why = std::string(kDisableEnvironment) + " is set: EGL is disabled for this process";
    return nullptr;
  }
  const ClientEgl egl = clientEgl();
  std::vector<std::string> attempts;
  std::optional<Found> found;
  if (options.platform != EglPlatform::kSurfaceless)
    found = tryDevicePlatform(egl, options, attempts);
  if (!found && options.platform != EglPlatform::kDevice)
    found = trySurfacelessPlatform(egl, options, attempts);
  if (!found) {
    why = std::string("no headless EGL context (platform ") + eglPlatformName(options.platform) +
          "): ";
    for (size_t a = 0; a < attempts.size(); ++a) why += (a ? "; " : "") + attempts[a];
    return nullptr;
  }
  std::unique_ptr<EglContext> result(new EglContext());
  Opened& opened = found->opened;
  result->mHandles->display = found->display;
  result->mHandles->context = opened.context;
  result->mHandles->surface = opened.surface;
  result->mPlatform = found->platform;
  result->mDeviceIndex = found->device;
  result->mWidth = options.width;
  result->mHeight = options.height;
  result->mPlatformDescription = std::move(found->label);
  result->mEglVersion = std::move(opened.eglVersion);
  result->mGlVendor = std::move(opened.gl.vendor);
  result->mGlRenderer = std::move(opened.gl.renderer);
  result->mGlVersion = std::move(opened.gl.version);
  result->mGlExtensions = std::move(opened.gl.extensions);
  result->mMaxTextureSize = opened.gl.maxTextureSize;
  result->mDescription = result->mPlatformDescription + ", " + result->mGlVendor + " " +
                         result->mGlRenderer + ", " + result->mGlVersion;
  return result;
}

std::unique_ptr<EglContext> EglContext::create(const EglOptions& options) {
  std::string reason;
  std::unique_ptr<EglContext> context = tryCreate(options, &reason);
  if (!context)
    fail("EGL", reason +
                    " (install Mesa's EGL: libegl1 libegl-mesa0 libgl1-mesa-dri, or the NVIDIA "
                    "driver's EGL; or use the CPU warp)");
  return context;
}

EglContext::~EglContext() {
  Handles& h = *mHandles;
  if (isCurrent()) eglMakeCurrent(h.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (h.surface != EGL_NO_SURFACE) eglDestroySurface(h.display, h.surface);
  if (h.context != EGL_NO_CONTEXT) eglDestroyContext(h.display, h.context);
}

bool EglContext::tryMakeCurrent(std::string* error) noexcept {
  const Handles& h = *mHandles;
  if (eglGetCurrentContext() == h.context) return true;
  if (eglMakeCurrent(h.display, h.surface, h.surface, h.context)) return true;
  const EGLint code = eglGetError();
  if (error) {
    try {
      *error = "eglMakeCurrent: " + eglErrorName(code) +
               (code == EGL_BAD_ACCESS ? " (the context is current in another thread; "
                                         "releaseCurrent() it there first)"
                                       : "");
    } catch (...) {
      // Out of memory for the message: the false return still reports the failure.
    }
  }
  return false;
}

void EglContext::makeCurrent() {
  std::string error;
  if (!tryMakeCurrent(&error)) fail("EGL", error);
}

void EglContext::releaseCurrent() noexcept {
  if (isCurrent())
    eglMakeCurrent(mHandles->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

bool EglContext::isCurrent() const noexcept {
  return mHandles->context != EGL_NO_CONTEXT && eglGetCurrentContext() == mHandles->context;
}

bool EglContext::surfaceless() const { return mHandles->surface == EGL_NO_SURFACE; }

bool EglContext::hasGlExtension(std::string_view name) const {
  return std::find(mGlExtensions.begin(), mGlExtensions.end(), name) != mGlExtensions.end();
}

ScopedCurrent::ScopedCurrent(EglContext& context)
    : mContext(context),
      mDisplay(eglGetCurrentDisplay()),
      mPrevious(eglGetCurrentContext()),
      mDraw(eglGetCurrentSurface(EGL_DRAW)),
      mRead(eglGetCurrentSurface(EGL_READ)),
      mApi(eglQueryAPI()) {
  context.makeCurrent();
}

ScopedCurrent::~ScopedCurrent() {
  if (mPrevious == mContext.mHandles->context) return;
  if (mPrevious == EGL_NO_CONTEXT)
    mContext.releaseCurrent();
  else
    eglMakeCurrent(mDisplay, mDraw, mRead, mPrevious);
  eglBindAPI(mApi);
}

std::string eglErrorName(int code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT:
      return "EGL_BAD_DEVICE_EXT";
    default: {
      char text[32];
      std::snprintf(text, sizeof text, "EGL error 0x%04X", static_cast<unsigned>(code));
      return text;
    }
  }
}

std::string glErrorName(unsigned code) {
  switch (code) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case 0x0507:  // GL_CONTEXT_LOST (OpenGL ES 3.2, KHR_robustness)
      return "GL_CONTEXT_LOST";
    case GL_FRAMEBUFFER_COMPLETE:
      return "GL_FRAMEBUFFER_COMPLETE";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS:
      return "GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_UNDEFINED:
      return "GL_FRAMEBUFFER_UNDEFINED";
    default: {
      char text[32];
      std::snprintf(text, sizeof text, "GL error 0x%04X", code);
      return text;
    }
  }
}

}  // namespace sw::pipes
