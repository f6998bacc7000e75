#pragma once
// The CPU warp, the last stage of shear-warp (Lacroute & Levoy 1994): the composited
// intermediate image(s) of a view mapped to the screen by each part's 3x3 projective warp,
// by inverse mapping (every screen pixel samples the intermediate image), over a background.
//
// Conventions (pipes/gl_warp.cpp's shader does the same arithmetic): screen pixel (px, py)
// is sampled at its centre (px + 0.5, py + 0.5), row 0 at the top; the intermediate position
// (u, v) = h.xy / h.z, h = inverse(screenFromIntermediate) (px + 0.5, py + 0.5, 1), is
// sampled bilinearly between the pixel centres floor(u - 0.5) and the next, texels outside
// the image reading zero, so nothing outside -0.5 < u < width + 0.5 (and likewise v) is
// sampled; a sample s with s.a > 0 becomes (s.rgb + (1 - s.a) background, s.a), anything
// else (h.z <= 0 included) is (background, 0).
//
// Precision (single precision, see screen_warp.cpp for the derivation): h is evaluated in
// double at an anchor pixel and (u, v) stepped from it in float along the row, relative to
// the anchor's cell, re-anchored so that no pixel is more than 64 intermediate pixels from
// its anchor's position; the bilinear filter and the compositing are float. Against the same
// warp evaluated in double (position, filter and compositing), each coordinate of a sample
// position is off by at most kWarpPositionErrorPx = 2^-15 intermediate pixels, so a channel
// differs by at most warpChannelErrorBound(): with texel values in [0, 1] and a background
// channel b, (1 + b) (2^-14 + 2^-20) <= 1.3e-4 on a white background, 1/30 of an 8-bit step.
// tests/unit/compositor/screen_warp_test.cpp measures it against a double oracle. A
// luminance-alpha image is filtered on its two channels and expanded to (tint l, a) before
// compositing: one more float rounding (under 2^-24 maxTexel, inside the 2^-20 allowance);
// with a white tint (grey) the result is bit-identical to warping its RGBA form.
//
// Work: per screen row, only the pixels whose centres can reach the intermediate image
// (coveredRunOfRow) are sampled; for split views the row is cut into runs of one part each
// (partRunsOfRow), exactly ViewPlan::partForScreen at every pixel centre. Rows are split into
// blocks over an optional thread pool; every pixel is computed the same way whatever the
// thread count, so the image is bit-identical for any pool (or none).

#include <cstdint>
#include <glm/vec3.hpp>
#include <utility>
#include <vector>

#include "compositor/intermediate_image.h"
#include "compositor/view_factorization.h"
#include "core/image.h"

namespace sw {
class ThreadPool;  // core/thread_pool.h
}  // namespace sw

namespace sw::compositor {

// Bound on the float position error of a sample, per coordinate, in intermediate pixels.
inline constexpr double kWarpPositionErrorPx = 1.0 / 32768.0;  // 2^-15
// Bound on one channel's difference from the double-precision warp, for intermediate images
// whose channels lie in [0, maxTexel] and a background channel `background`: the bilinear
// filter changes by at most maxTexel per intermediate pixel along each axis, and its float
// arithmetic and the compositing add under 2^-20 max(maxTexel, 1).
inline double warpChannelErrorBound(double maxTexel, double background) {
  const double b = background < 0.0 ? -background : background;
  return (1.0 + b) * (2.0 * kWarpPositionErrorPx * maxTexel +
                      (1.0 / 1048576.0) * (maxTexel > 1.0 ? maxTexel : 1.0));
}

// Inverse-mapping CPU warp of a view plan: every screen pixel centre is mapped back through
// the screenFromIntermediate of the part its ray belongs to and that part's intermediate image
// sampled bilinearly at that point (zero outside); the result is composited over
// `background`. pool: rows are spread over its threads (nullptr: the calling thread only);
// the image does not depend on it.
Image warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background,
                       ThreadPool* pool = nullptr);
// Into an existing image (every pixel is written), so a frame loop allocates nothing.
// Returns the number of screen pixels that sampled an intermediate image (those inside the
// per-row covered runs of their part), the warp's unit of work.
int64_t warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                         const glm::dvec3& background, Image& out, ThreadPool* pool = nullptr);

// What the last warp into one image left behind: per screen row, the pixels [first, last) it
// sampled (or filled inside that span); every pixel outside them holds (background, 0).
// Kept beside the image by a frame loop (FrameBuffers), it lets the next warp into the same
// image skip writing the background over pixels that already hold it: the covered region
// moves little from frame to frame, and filling the rest of a 512 x 512 float screen every
// frame was an eighth of the warp (docs/performance.md, "The warp writes only what changed").
// It describes one image at one address, size and background; a warp into anything else
// starts it afresh (every pixel written once). Whoever writes into the image between warps
// must call forget().
class WarpFootprint {
 public:
  void forget() { mRows.clear(); }

  // Whether it describes `image` with `background` (else the next warp writes every pixel).
  bool describes(const Image& image, const glm::dvec3& background) const {
    return !mRows.empty() && mPixels == image.pixels().data() && mWidth == image.width() &&
           static_cast<int>(mRows.size()) == image.height() && mBackground == background;
  }
  // Starts describing `image`, all of whose pixels may differ from the background.
  void reset(const Image& image, const glm::dvec3& background);

  std::pair<int, int>& row(int y) { return mRows[static_cast<size_t>(y)]; }

 private:
  const void* mPixels = nullptr;
  int mWidth = 0;
  glm::dvec3 mBackground{0.0};
  std::vector<std::pair<int, int>> mRows;  // [first, last) per row
};

// The same warp into an existing image, writing only the pixels that can differ from what
// `footprint` says the last warp into it left: the result is bit-identical to the plain
// warp's. footprint is updated for the next frame.
int64_t warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                         const glm::dvec3& background, Image& out, ThreadPool* pool,
                         WarpFootprint& footprint);

// The warp's per-row decisions, exposed for tests. Pixels [begin, end) of a screen row.
struct PixelRun {
  int begin = 0, end = 0;
  int part = -1;
};
// Screen row py of a width x height screen as consecutive runs covering [0, width), each of
// one part: run.part == plan.partForScreen(px + 0.5, py + 0.5, width, height) for every
// pixel px of the run (-1: no part). partForScreen is evaluated only near the row's pyramid
// boundaries (see screen_warp.cpp).
std::vector<PixelRun> partRunsOfRow(const ViewPlan& plan, int width, int height, int py);
// The pixels of screen row py (of a screen `width` pixels wide) whose centres map to
// -0.5 < u < imageWidth + 0.5, -0.5 < v < imageHeight + 0.5 with h.z > 0 (the only ones that
// can sample a non-zero texel), widened by a pixel on each side; part is unused (-1).
PixelRun coveredRunOfRow(const Factorization& f, int imageWidth, int imageHeight, int width,
                         int py);

}  // namespace sw::compositor
