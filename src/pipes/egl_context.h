#pragma once
// A headless OpenGL ES 3 context for one display pipe, through EGL without a window system:
// the EGL device platform (EGL_EXT_platform_device, the way to reach an NVIDIA GPU without
// X) where it lists a device that can create a context, otherwise Mesa's surfaceless
// platform (EGL_MESA_platform_surfaceless, llvmpipe on a machine without a GPU). The pipe
// renders into its own framebuffer objects (gl_warp.h); the context is made current without
// a surface where EGL_KHR_surfaceless_context allows it, else with a pbuffer of the pipe's
// size.
//
// One context per pipe; any number per process. A context is current in at most one thread
// at a time: a pipe thread calls makeCurrent() once and keeps it; handing a context to
// another thread needs releaseCurrent() on the old one first. Creation leaves the calling
// thread's current context as it found it.
//
// This header includes no EGL or GL header, so that code above the pipes stays free of GL.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sw::pipes {

enum class EglPlatform {
  kAuto,         // the device platform if one of its devices works, else surfaceless
  kDevice,       // EGL_EXT_platform_device only
  kSurfaceless,  // EGL_MESA_platform_surfaceless only
};

const char* eglPlatformName(EglPlatform platform);

struct EglOptions {
  EglPlatform platform = EglPlatform::kAuto;
  // Device platform: the index into eglQueryDevicesEXT's list, or -1 for the first device
  // that creates a context, hardware devices before Mesa's software device.
  int deviceIndex = -1;
  // The pipe's output in pixels: the pbuffer's size where a pbuffer is needed.
  int width = 16, height = 16;
  // Make the context current with a pbuffer even where EGL_KHR_surfaceless_context would
  // allow no surface (for drivers whose surfaceless path misbehaves, and to test this one).
  bool pbuffer = false;
};

class EglContext {
 public:
  // Environment: SW_EGL_DISABLE=1 makes every creation fail with that as the reason, so a
  // program's CPU-warp fallback can be exercised on a machine that has EGL.
  static constexpr const char* kDisableEnvironment = "SW_EGL_DISABLE";

  // nullptr when no context can be created; `reason` (if given) then says why, naming each
  // attempt's failing call and error ("eglInitialize: EGL_NOT_INITIALIZED"), so the caller
  // can fall back to the CPU warp and log it. Never throws for EGL failures.
  static std::unique_ptr<EglContext> tryCreate(const EglOptions& options,
                                               std::string* reason = nullptr);
  // The same, throwing sw::Error with the reason and the likely fix.
  static std::unique_ptr<EglContext> create(const EglOptions& options);

  // Releases the context and its surface (never throws). The EGL display stays
  // initialised for the process's other and later contexts: it is shared by all of them.
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current in the calling thread; throws sw::Error ("eglMakeCurrent:
  // EGL_BAD_ACCESS: ...") when it cannot, typically because another thread holds it.
  void makeCurrent();
  // The same without throwing, for the per-frame path: false and `error` set on failure.
  bool tryMakeCurrent(std::string* error) noexcept;
  // Releases it from the calling thread if it is current there.
  void releaseCurrent() noexcept;
  bool isCurrent() const noexcept;

  // What was opened, for logs: "EGL surfaceless, Mesa/X.org llvmpipe (LLVM 15.0.6, 256
  // bits), OpenGL ES 3.2 Mesa 22.3.6".
  const std::string& description() const { return mDescription; }
  EglPlatform platform() const { return mPlatform; }  // kDevice or kSurfaceless
  int deviceIndex() const { return mDeviceIndex; }    // -1 for surfaceless
  const std::string& platformDescription() const { return mPlatformDescription; }
  const std::string& eglVersion() const { return mEglVersion; }  // EGL_VENDOR EGL_VERSION
  const std::string& glVendor() const { return mGlVendor; }
  const std::string& glRenderer() const { return mGlRenderer; }
  const std::string& glVersion() const { return mGlVersion; }
  bool surfaceless() const;  // made current without a surface
  int maxTextureSize() const { return mMaxTextureSize; }
  bool hasGlExtension(std::string_view name) const;
  int width() const { return mWidth; }
  int height() const { return mHeight; }

  struct Handles;  // the EGL objects, defined where EGL is included

 private:
  EglContext();
  friend class ScopedCurrent;

  std::unique_ptr<Handles> mHandles;
  EglPlatform mPlatform = EglPlatform::kSurfaceless;
  int mDeviceIndex = -1;
  int mWidth = 0, mHeight = 0;
  std::string mDescription, mPlatformDescription, mEglVersion;
  std::string mGlVendor, mGlRenderer, mGlVersion;
  std::vector<std::string> mGlExtensions;
  int mMaxTextureSize = 0;
};

// Makes a context current in the calling thread for the scope's lifetime, then restores what
// was current there before (nothing, or another context): for setup and teardown code that
// must not disturb the thread's per-frame context. Throws like makeCurrent().
class ScopedCurrent {
 public:
  explicit ScopedCurrent(EglContext& context);
  ~ScopedCurrent();
  ScopedCurrent(const ScopedCurrent&) = delete;
  ScopedCurrent& operator=(const ScopedCurrent&) = delete;

 private:
  EglContext& mContext;
  // The previous EGLDisplay, EGLContext, draw and read EGLSurface and bound API, kept
  // opaque so that this header needs no EGL header.
  void* mDisplay = nullptr;
  void* mPrevious = nullptr;
  void* mDraw = nullptr;
  void* mRead = nullptr;
  unsigned mApi = 0;
};

// "EGL_BAD_MATCH" for an eglGetError() code, "GL_INVALID_OPERATION" for a glGetError() code,
// "GL_FRAMEBUFFER_UNSUPPORTED" for a glCheckFramebufferStatus() result; the hexadecimal code
// for anything unknown.
std::string eglErrorName(int code);
std::string glErrorName(unsigned code);

}  // namespace sw::pipes
