#pragma once
// The display pipe's warp on the GPU: the same inverse-mapping 3x3 projective warp as the CPU
// compositor::warpPlanToScreen (Lacroute & Levoy 1994, the final 2D warp of the shear-warp
// factorization), as one fragment shader over an offscreen framebuffer, in OpenGL ES 3.
//
// Per screen pixel centre (px + 0.5, py + 0.5), row 0 at the top:
//   - multi-part plans: the part whose pyramid holds the pixel's ray (ViewPlan::partForScreen
//     ported to the shader: ray direction in index space, largest physical component);
//   - the inverse warp inverse(screenFromIntermediate) to intermediate (u, v);
//   - bilinear between the pixel centres floor(u - 0.5) and the next, zero outside the image,
//     with texelFetch (the CPU's arithmetic, no fixed-function filtering);
//   - premultiplied colour over the background: rgb + (1 - a) background, alpha a (no
//     SRC_ALPHA blending, which would multiply the colour by alpha a second time).
//
// Precision: the shader works in 32-bit float. The matrices are composed in double and
// passed relative to the screen centre (h = h(centre) + M (p - centre), scaled so that h.z
// is 1 at the centre), so float rounding moves a sample by about 1e-7 of its intermediate
// coordinate (1e-4 px at u = 1000): the output differs from the CPU's by that times the
// image gradient, far below an 8-bit step. A ray within float rounding of a pyramid boundary
// can pick the neighbouring part, which holds the same ray (parts overlap by a margin) but
// resampled along another axis.
//
// Formats: RGBA32F textures, so the GPU sees exactly the compositor's float image (RGBA16F
// would halve the upload but round each channel to 11 bits, 5e-4 relative, and differ from
// the CPU warp; GLES 3 cannot filter RGBA32F linearly without OES_texture_float_linear,
// which the texelFetch bilinear does not need). A luminance-alpha image (intermediate_image.h)
// uploads as RG32F, half the bytes, and the shader expands the filtered (l, a) to
// (tint l, a) as the CPU warp does. Output RGBA32F where EXT_color_buffer_float
// allows rendering to it, read back as float with no conversion; otherwise RGBA8, whose
// readback is quantised to 1/255 and clamped to [0, 1].
//
// Orientation: framebuffer row r holds screen row r, so the image is upside down by GL's
// convention and glReadPixels, which returns the bottom row first, writes the top row first:
// straight into sw::Image with no flip.
//
// Threads: a GlWarp belongs to its EglContext (which must outlive it) and is used from one
// thread at a time; warp() makes the context current in the calling thread and leaves it so.

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "compositor/intermediate_image.h"
#include "compositor/view_factorization.h"
#include "core/image.h"
#include "pipes/egl_context.h"

namespace sw::pipes {

struct GlWarpOptions {
  // An RGBA32F colour buffer where the context can render to one (EXT_color_buffer_float);
  // false forces the RGBA8 fallback (output quantised to 8 bits).
  bool floatTarget = true;
  // glFinish after the upload and after the draw, so that each stage's time is its own
  // (without it the readback also waits for the upload and the draw). The stages are serial
  // anyway: the readback cannot start before the draw has finished.
  bool finishEachStage = true;
};

// Milliseconds of wall-clock time per stage of the last warp().
struct GlWarpTimings {
  double uploadMs = 0.0;
  double drawMs = 0.0;
  double readbackMs = 0.0;
  int64_t uploadedBytes = 0;
  int texturesAllocated = 0;  // textures (re)allocated by this frame, 0 once sizes settle
  double totalMs() const { return uploadMs + drawMs + readbackMs; }
};

class GlWarp {
 public:
  // Compiles the shader and checks the formats; throws sw::Error naming the failing call
  // (with the shader log) when the context cannot do the warp. Leaves the calling thread's
  // current context as it was.
  explicit GlWarp(EglContext& context, const GlWarpOptions& options = {});
  ~GlWarp();
  GlWarp(const GlWarp&) = delete;
  GlWarp& operator=(const GlWarp&) = delete;

  // Writes every pixel of `out` (its size is the pipe's output, W x H) as
  // warpPlanToScreen(plan, images, background, out) does, images[p] being part p's
  // intermediate image (premultiplied). `valid`, if not empty, has one window per part
  // outside which that image is zero (its touchedWindow(), or what a codec decoded): only
  // that window is uploaded and texels outside it read as zero. Empty: the whole images.
  // Either way only the rows and columns the screen can see (intermediateRegionFor) are
  // uploaded. Textures are kept across frames and grow only when an image outgrows them.
  //
  // The per-frame path does not throw: a GL or EGL failure returns false, fills `out` with
  // the background (alpha 0), and error() names the call and the error
  // ("glReadPixels: GL_OUT_OF_MEMORY"); the pipe can fall back to the CPU warp. Programming
  // errors (images.size() != plan.parts.size(), wrong `valid` size) are SW_CHECK failures.
  [[nodiscard]] bool warp(const compositor::ViewPlan& plan,
                          const std::vector<compositor::IntermediateImage>& images,
                          const glm::dvec3& background, Image& out,
                          std::span<const compositor::PixelWindow> valid = {});

  const std::string& error() const { return mError; }  // empty after a successful warp
  const GlWarpTimings& timings() const { return mTimings; }
  bool floatTarget() const { return mFloatTarget; }  // RGBA32F output (else RGBA8)
  // For logs: "RGBA32F textures (texelFetch bilinear), RGBA32F colour buffer".
  std::string description() const;

 private:
  struct Texture {
    unsigned name = 0;
    int width = 0, height = 0;  // allocated size, at least the image's
    unsigned format = 0;        // GL_RGBA32F or GL_RG32F (the image's layout)
  };
  bool check(const char* call);
  bool ensureTarget(int width, int height);
  bool upload(size_t part, const compositor::IntermediateImage& image,
              const compositor::PixelWindow& window);
  void deleteObjects() noexcept;
  // The stages of warp(), in order. uploadParts: each part's visible window (windows[p],
  // empty where nothing is visible) into its texture; beginDraw: the target bound and cleared
  // to the background, the program's fixed uniforms set, returning the reference pixel the
  // matrices are relative to; setSelection (split views only): the ray uniforms that pick
  // each fragment's pyramid; drawParts: one triangle per part with a visible window;
  // readBack: the target into `out` (false, with error(), when glReadPixels fails).
  bool uploadParts(const compositor::ViewPlan& plan,
                   const std::vector<compositor::IntermediateImage>& images,
                   std::span<const compositor::PixelWindow> valid, int width, int height,
                   std::vector<compositor::PixelWindow>& windows);
  glm::dvec2 beginDraw(int width, int height, const glm::vec3& background);
  void setSelection(const compositor::ViewPlan& plan, int width, int height,
                    const glm::dvec2& reference);
  void drawParts(const compositor::ViewPlan& plan,
                 const std::vector<compositor::IntermediateImage>& images,
                 const std::vector<compositor::PixelWindow>& windows, const glm::dmat3& fromOffset);
  bool readBack(Image& out);

  EglContext& mContext;
  GlWarpOptions mOptions;
  bool mFloatTarget = false;
  std::string mError;
  GlWarpTimings mTimings;
  unsigned mProgram = 0, mVertexArray = 0, mFramebuffer = 0, mColorBuffer = 0;
  int mTargetWidth = 0, mTargetHeight = 0;
  int mMaxRenderbufferSize = 0;
  std::vector<Texture> mTextures;   // one per part slot
  std::vector<uint8_t> mReadback8;  // RGBA8 fallback's staging buffer
  struct Uniforms {
    int image = -1, window = -1, imageSize = -1, pixelReference = -1;
    int intermediateFromOffset = -1, background = -1, select = -1, pyramidMask = -1;
    int rayFromOffset = -1, rayWFromOffset = -1, spacing = -1, luminance = -1, tint = -1;
  } mUniforms;
};

}  // namespace sw::pipes
