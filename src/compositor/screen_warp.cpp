#include "compositor/screen_warp.h"

#include <emmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <tuple>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/thread_pool.h"

namespace sw::compositor {

namespace {

// At most this many pixels share one double-precision anchor.
constexpr int kAnchorPixels = 64;
// A pixel's position is stepped at most this far (intermediate pixels, per coordinate) from
// its anchor's, and h.z stays within these factors of the anchor's: the bounds the error
// derivation below relies on.
constexpr double kMaxOffsetPx = 64.0;
constexpr double kMinDepthRatio = 0.75, kMaxDepthRatio = 4.0 / 3.0;
// A view has at most one part per pyramid.
constexpr size_t kMaxParts = 6;
// Rows per task on a thread pool: 64 tasks for a 512-row screen.
constexpr int kRowsPerTask = 8;

// Precision of the stepped positions. Anchor pixel a is evaluated in double:
// h_a = m0 (a + 0.5) + m1 (py + 0.5) + m2, (u_a, v_a) = h_a.xy / h_a.z. Pixel a + k is then,
// exactly,
//   u = u_a + k e / (1 + k c),  e = (m0.x - u_a m0.z) / h_a.z,  c = m0.z / h_a.z
// (and v alike), which the float loop evaluates relative to the anchor's cell:
//   gx = fu + (k e) / (1 + k c),  fu = (u_a - 0.5) - floor(u_a - 0.5) in [0, 1),
// cell floor(u_a - 0.5) + floor(gx), weight gx - floor(gx) (exact in float). A block is cut
// short so that |k e / (1 + k c)| <= T = 64 and 1 + k c lies in [3/4, 4/3]; both hold on the
// whole block when they hold at its last pixel (u is monotone in k where 1 + k c > 0, and
// 1 + k c is linear). With eps = 2^-24 the float unit roundoff and |k c| <= 1/3: 1 + k c is
// off by 1.89 eps relative, its reciprocal by 2.89 eps, the offset k e / (1 + k c) (with the
// roundings of e and of k e) by 5.89 eps, i.e. 5.89 eps T; fu is off by eps / 2 and the sum
// rounds by eps (1 + T). Together
//   |gx - gx_exact| <= eps (1.5 + 6.89 T) = 443 eps = 2.64e-5 <= 2^-15 intermediate pixels,
// whatever the image size (a float u itself would be off by eps |u|: 1.2e-4 pixels at
// u = 2048). The double anchors add rounding of order 1e-16 of the matrix entries, far under
// 1e-9 pixels. The bilinear filter changes by at most max |texel difference| <= maxTexel per
// intermediate pixel along each axis; its three float lerps add at most 6 eps maxTexel and the
// compositing 3 eps (maxTexel + background): warpChannelErrorBound in the header.

struct PartWarp {
  glm::dmat3 intermediateFromScreen{1.0};
  const IntermediateImage* image = nullptr;
};

// The four texels of cell (x0, y0) where it crosses the image border, texels outside the
// image reading zero: (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1), each `kChannels`
// floats. Not inlined: the filter then reads these through a pointer, as it reads the image,
// so the compiler keeps one straight-line vector filter instead of merging scalar values from
// two paths.
template <int kChannels>
[[gnu::noinline]] void edgeTexels(const IntermediateImage& image, int x0, int y0, float* edge) {
  const int w = image.width(), h = image.height();
  const auto texel = [&](int x, int y, float* out) {
    const bool outside = x < 0 || y < 0 || x >= w || y >= h;
    const float* in = outside ? nullptr : image.rowData(y) + static_cast<size_t>(x) * kChannels;
    for (int c = 0; c < kChannels; ++c) out[c] = outside ? 0.0f : in[c];
  };
  texel(x0, y0, edge);
  texel(x0 + 1, y0, edge + kChannels);
  texel(x0, y0 + 1, edge + 2 * kChannels);
  texel(x0 + 1, y0 + 1, edge + 3 * kChannels);
}

// The bilinear filter of one pixel and its compositing, on all channels at once: the
// GL shader's lerps between the texel centres c00 = (x, y), c10 = (x + 1, y), c01 = (x, y + 1)
// and c11, then s + (1 - s.a) empty with empty = (background, 0), i.e. rgb over the
// background and alpha kept ((1 - a) 0 adds an exact zero), replaced by `empty` where the
// sample has no alpha. A luminance-alpha sample (l, a) is first expanded to (tint l, a):
// with a white tint that multiplication is exact, so a grey image warps to the same bits
// as its RGBA form. Loops over the channels of plain floats with no branch between the loads
// and the store: the form GCC 12's SLP vectoriser turns into one SSE2 register per texel
// (the same arithmetic on glm::vec4 values, or with the choice of `empty` folded into the
// store, stays scalar).
template <int kChannels>
inline void filterPixel(const float* __restrict c00, const float* __restrict c10,
                        const float* __restrict c01, const float* __restrict c11, float tx,
                        float ty, const float* __restrict empty, const float* __restrict tint,
                        float* __restrict out) {
  float s[kChannels];
  for (int c = 0; c < kChannels; ++c) {
    const float upper = c00[c] + tx * (c10[c] - c00[c]);
    const float lower = c01[c] + tx * (c11[c] - c01[c]);
    s[c] = upper + ty * (lower - upper);
  }
  float rgba[4];
  if constexpr (kChannels == 4) {
    for (int c = 0; c < 4; ++c) rgba[c] = s[c];
  } else {
    for (int c = 0; c < 3; ++c) rgba[c] = tint[c] * s[0];
    rgba[3] = s[1];
  }
  const float transmitted = 1.0f - rgba[3];
  for (int c = 0; c < 4; ++c) out[c] = rgba[c] + transmitted * empty[c];
  if (!(rgba[3] > 0.0f))
    for (int c = 0; c < 4; ++c) out[c] = empty[c];
}

// filterPixel<2> for four pixels whose texels all lie in the image, one pixel per SSE2 lane:
// each pixel's upper and lower texel pairs, (l, a, l, a), are one 16-byte load each,
// transposed so that a register holds one texel channel of the four pixels. Each lane then
// performs filterPixel<2>'s float operations in its order (no FMA in the SSE2 baseline, no
// reassociation), so a pixel is bit-identical whichever of the two computes it, and a grey
// image still warps to the bits of its RGBA form (docs/performance.md, "The warp in float").
// The scalar form took 40-odd instructions a pixel, a sixth of a one-thread frame in `perf`.
class LuminanceQuad {
 public:
  using Texels = std::pair<const float*, const float*>;  // upper and lower (l, a, l, a)

  LuminanceQuad(const glm::vec3& tint, const glm::vec4& empty) {
    for (int c = 0; c < 3; ++c) mTint[c] = _mm_set1_ps(tint[c]);
    for (int c = 0; c < 4; ++c) mEmpty[c] = _mm_set1_ps(empty[c]);
  }

  void filter(const std::array<Texels, 4>& texels, const float* tx, const float* ty,
              float* out) const {
    __m128 upper[4], lower[4];  // after the transposes: l0, a0, l1, a1 of four pixels
    for (int p = 0; p < 4; ++p) {
      upper[p] = _mm_loadu_ps(texels[p].first);
      lower[p] = _mm_loadu_ps(texels[p].second);
    }
    _MM_TRANSPOSE4_PS(upper[0], upper[1], upper[2], upper[3]);
    _MM_TRANSPOSE4_PS(lower[0], lower[1], lower[2], lower[3]);
    const __m128 wx = _mm_load_ps(tx), wy = _mm_load_ps(ty);
    __m128 s[2];
    for (int c = 0; c < 2; ++c) {
      const __m128 up = lerp(upper[c], upper[c + 2], wx);
      const __m128 low = lerp(lower[c], lower[c + 2], wx);
      s[c] = lerp(up, low, wy);
    }
    const __m128 transmitted = _mm_sub_ps(_mm_set1_ps(1.0f), s[1]);
    const __m128 keep = _mm_cmpgt_ps(s[1], _mm_setzero_ps());
    __m128 rgba[4];
    for (int c = 0; c < 4; ++c) {
      const __m128 value = c < 3 ? _mm_mul_ps(mTint[c], s[0]) : s[1];
      const __m128 composited = _mm_add_ps(value, _mm_mul_ps(transmitted, mEmpty[c]));
      rgba[c] = _mm_or_ps(_mm_and_ps(keep, composited), _mm_andnot_ps(keep, mEmpty[c]));
    }
    _MM_TRANSPOSE4_PS(rgba[0], rgba[1], rgba[2], rgba[3]);
    for (int p = 0; p < 4; ++p) _mm_storeu_ps(out + 4 * p, rgba[p]);
  }

 private:
  // a + t (b - a), filterPixel's lerp.
  static __m128 lerp(__m128 a, __m128 b, __m128 t) {
    return _mm_add_ps(a, _mm_mul_ps(t, _mm_sub_ps(b, a)));
  }
  __m128 mTint[3], mEmpty[4];
};

// One anchor block's pixels as warpRun's first loop leaves them: pixel k samples cell
// (x0 + cellX[k], y0 + cellY[k]) with weights (weightX[k], weightY[k]) if inside[k].
struct AnchorCells {
  int x0 = 0, y0 = 0;
  alignas(16) float weightX[kAnchorPixels], weightY[kAnchorPixels];
  alignas(16) int32_t cellX[kAnchorPixels], cellY[kAnchorPixels], inside[kAnchorPixels];
};

// The bilinear filter of the n pixels of one anchor block, given their cells (warpRun's first
// loop), into out[0, n).
template <int kChannels>
void filterBlock(const IntermediateImage& image, const AnchorCells& cells, int n,
                 const glm::vec4& empty, glm::vec4* out) {
  const glm::vec3 tint = image.tint();
  const unsigned lastCellX = static_cast<unsigned>(image.width() - 1);
  const unsigned lastCellY = static_cast<unsigned>(image.height() - 1);
  const int x0 = cells.x0, y0 = cells.y0;
  const int32_t *cellX = cells.cellX, *cellY = cells.cellY, *inside = cells.inside;
  const float *weightX = cells.weightX, *weightY = cells.weightY;
  float edge[4 * kChannels];
  // Texels (cx, cy), (cx + 1, cy) at top[0], top[1] and (cx, cy + 1), (cx + 1, cy + 1)
  // at bottom[0], bottom[1]: in the image when 0 <= cx < w - 1 and 0 <= cy < h - 1.
  const auto interior = [&](int k) {
    return inside[k] && static_cast<unsigned>(x0 + cellX[k]) < lastCellX &&
           static_cast<unsigned>(y0 + cellY[k]) < lastCellY;
  };
  const auto texelsAt = [&](int k) {
    const int cx = x0 + cellX[k], cy = y0 + cellY[k];
    return std::pair(image.rowData(cy) + static_cast<size_t>(cx) * kChannels,
                     image.rowData(cy + 1) + static_cast<size_t>(cx) * kChannels);
  };
  const auto onePixel = [&](int k) {
    if (!inside[k]) {
      out[k] = empty;
      return;
    }
    const float *top = edge, *bottom = edge + 2 * kChannels;
    if (interior(k))
      std::tie(top, bottom) = texelsAt(k);
    else
      edgeTexels<kChannels>(image, x0 + cellX[k], y0 + cellY[k], edge);
    filterPixel<kChannels>(top, top + kChannels, bottom, bottom + kChannels, weightX[k], weightY[k],
                           glm::value_ptr(empty), glm::value_ptr(tint), glm::value_ptr(out[k]));
  };
  int k = 0;
  if constexpr (kChannels == 2) {
    const LuminanceQuad quad(tint, empty);
    for (; k + 4 <= n; k += 4) {
      if (!(interior(k) && interior(k + 1) && interior(k + 2) && interior(k + 3))) {
        for (int q = k; q < k + 4; ++q) onePixel(q);
        continue;
      }
      quad.filter({texelsAt(k), texelsAt(k + 1), texelsAt(k + 2), texelsAt(k + 3)}, weightX + k,
                  weightY + k, glm::value_ptr(out[k]));
    }
  }
  for (; k < n; ++k) onePixel(k);
}

// How many pixels, at most `limit`, share the anchor h (position (ua, va)): the block is
// halved until its last pixel lies within kMaxOffsetPx of the anchor's position and its h.z
// within [kMinDepthRatio, kMaxDepthRatio] of the anchor's, the bounds of the error derivation.
[[gnu::always_inline]] inline int anchorBlock(const glm::dvec3& h, const glm::dvec3& step,
                                              double ua, double va, int limit) {
  int n = limit;
  for (; n > 1; n = (n + 1) / 2) {
    const glm::dvec3 last = h + step * static_cast<double>(n - 1);
    const double ratio = last.z / h.z;
    if (ratio >= kMinDepthRatio && ratio <= kMaxDepthRatio &&
        std::abs(last.x / last.z - ua) <= kMaxOffsetPx &&
        std::abs(last.y / last.z - va) <= kMaxOffsetPx)
      break;
  }
  return n;
}

// Warps pixels [begin, end) of screen row py, all of whose rays belong to `part`, into row.
//
// Vectorisation: GCC 12's auto-vectoriser at -O3, checked with -fopt-info-vec-optimized and
// in the assembly. Not Highway: with static dispatch Debian's libhwy 1.0.3 compiles, for the
// SSE2-only baseline this project builds for, to one lane; with dynamic dispatch (AVX-512
// gathers, 16 pixels a vector) the warp was measured slower than this code
// (docs/performance.md, "The warp on Highway, tried"). The first loop below, the per-pixel
// positions, runs four pixels per SSE2 register (divps, cvttps2dq, cvtdq2ps, compares and masks,
// all SSE2; a -march=x86-64-v3 build gets eight per AVX2 register from the same source, with FMA
// contraction, which only removes roundings the bound counts). The second loop gathers four RGBA
// texels per pixel, which SSE2 cannot do across pixels (no gather); there each texel is one SSE2
// register and the lerps and the compositing are four channels wide (filterPixel); a two-channel
// (luminance-alpha) texel would fill half a register, so there four interior pixels share
// the registers instead, one per lane (LuminanceQuad, filterBlock). Every pixel goes
// through the same float operations in the same order whether the vector body or the scalar
// tail of a loop handles it (no -ffast-math), so a pixel does not depend on where its row,
// run or block starts.
template <int kChannels>
void warpRun(const PartWarp& part, double y, int begin, int end, glm::vec4* row,
             const glm::vec3& background) {
  const glm::dmat3& m = part.intermediateFromScreen;
  const IntermediateImage& image = *part.image;
  const glm::dvec3 rowOrigin = m[1] * y + m[2];  // h at x = 0
  const glm::dvec3 step = m[0];                  // dh / dx
  const glm::vec4 empty(background, 0.0f);
  AnchorCells cells;
  float* weightX = cells.weightX;
  float* weightY = cells.weightY;
  int32_t *cellX = cells.cellX, *cellY = cells.cellY, *inside = cells.inside;
  int px = begin;
  while (px < end) {
    const glm::dvec3 h = rowOrigin + step * (px + 0.5);
    const double ua = h.x / h.z, va = h.y / h.z;
    // Behind the eye, or so far outside the image (or so close to the horizon) that no pixel
    // within kMaxOffsetPx of it can sample: background. Also keeps the cells below 2^24.
    constexpr double kFar = 1e7;
    if (!(h.z > 0.0 && std::abs(ua) < kFar && std::abs(va) < kFar)) {
      row[px++] = empty;
      continue;
    }
    const int n = anchorBlock(h, step, ua, va, std::min(kAnchorPixels, end - px));
    const double gxa = ua - 0.5, gya = va - 0.5;
    const double baseX = std::floor(gxa), baseY = std::floor(gya);
    const int x0 = cells.x0 = static_cast<int>(baseX);
    const int y0 = cells.y0 = static_cast<int>(baseY);
    const float fu = static_cast<float>(gxa - baseX), fv = static_cast<float>(gya - baseY);
    const float c = static_cast<float>(step.z / h.z);
    const float ex = static_cast<float>((step.x - ua * step.z) / h.z);
    const float ey = static_cast<float>((step.y - va * step.z) / h.z);
    // Sampled where -1 < gx < width in absolute cells: exact small integers in float.
    const float loX = static_cast<float>(-1 - x0), hiX = static_cast<float>(image.width() - x0);
    const float loY = static_cast<float>(-1 - y0), hiY = static_cast<float>(image.height() - y0);
    for (int k = 0; k < n; ++k) {
      const float kf = static_cast<float>(k);
      const float r = 1.0f / (1.0f + kf * c);
      const float gx = fu + kf * ex * r;
      const float gy = fv + kf * ey * r;
      // |gx|, |gy| <= kMaxOffsetPx + 2 here, so the truncations cannot overflow; floor from
      // truncation without a rounding instruction (SSE2 has none).
      const int32_t truncX = static_cast<int32_t>(gx), truncY = static_cast<int32_t>(gy);
      const int32_t fx = truncX - (static_cast<float>(truncX) > gx ? 1 : 0);
      const int32_t fy = truncY - (static_cast<float>(truncY) > gy ? 1 : 0);
      cellX[k] = fx;
      cellY[k] = fy;
      weightX[k] = gx - static_cast<float>(fx);
      weightY[k] = gy - static_cast<float>(fy);
      inside[k] = (gx > loX) & (gx < hiX) & (gy > loY) & (gy < hiY);
    }
    filterBlock<kChannels>(image, cells, n, empty, row + px);
    px += n;
  }
}

// The pixels of a row whose centres x + 0.5 satisfy the five half-planes of h(x) = a + b x
// that make a sample possibly non-zero: h.z > 0, u > -0.5, u < W + 0.5, v > -0.5,
// v < H + 0.5 (each linear in h once multiplied by h.z > 0). Their intersection is one
// interval of x; a root is off by rounding of order 1e-16 of its terms over the slope, so
// the slack below (a pixel plus 1e-9 of that) keeps every pixel the double warp samples.
PixelRun coveredRun(const glm::dmat3& m, int imageWidth, int imageHeight, int width, double y) {
  if (imageWidth <= 0 || imageHeight <= 0 || width <= 0) return {0, 0, -1};
  const glm::dvec3 a = m[1] * y + m[2], b = m[0];
  const glm::dvec3 scale =
      glm::abs(m[0]) * static_cast<double>(width) + glm::abs(m[1]) * y + glm::abs(m[2]);
  const double w = imageWidth + 0.5, h = imageHeight + 0.5;
  const std::array<glm::dvec3, 5> planes = {glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(1.0, 0.0, 0.5),
                                            glm::dvec3(-1.0, 0.0, w), glm::dvec3(0.0, 1.0, 0.5),
                                            glm::dvec3(0.0, -1.0, h)};
  double lo = -1.0, hi = width + 1.0;  // continuous x
  for (const glm::dvec3& plane : planes) {
    const double alpha = glm::dot(plane, a), beta = glm::dot(plane, b);
    if (beta == 0.0) {
      if (!(alpha > 0.0)) return {0, 0, -1};
      continue;
    }
    const double root = -alpha / beta;
    const double slack = 1.0 + 1e-9 * glm::dot(glm::abs(plane), scale) / std::abs(beta);
    if (beta > 0.0)
      lo = std::max(lo, root - slack);
    else
      hi = std::min(hi, root + slack);
  }
  if (!(lo <= hi)) return {0, 0, -1};
  // Pixels p with lo <= p + 0.5 <= hi.
  const double first = std::clamp(std::ceil(lo - 0.5), 0.0, static_cast<double>(width));
  const double last = std::clamp(std::floor(hi - 0.5) + 1.0, 0.0, static_cast<double>(width));
  return {static_cast<int>(first), std::max(static_cast<int>(first), static_cast<int>(last)), -1};
}

// Which part each pixel of a row belongs to, as runs, equal to ViewPlan::partForScreen at
// every pixel centre without calling it per pixel.
//
// partForScreen unprojects the pixel centre to point P = indexFromClip (ndc.x, ndc.y, 0.5, 1)
// and takes the pyramid of d = P.xyz / P.w - eye: the largest |s_a d_a| (s the spacing, ties
// to the lower axis) and the sign of d_a. Along a row P is linear in x, so with
// n = P.xyz - eye P.w (= d P.w) the functions g_a = s_a n_a and w = P.w are linear too, and
// the decision is constant between the roots of g_a - g_b, g_a + g_b (|g_a| = |g_b|), g_a and
// w. partForScreen's rounding of |P.w| s_a d_a is below 10 eps K_a (eps = 2^-53, K_a =
// 2 (sum_c |M_ca| + |eye_a| sum_c |M_cw|) bounds the magnitudes of its terms on the screen,
// where |ndc| <= 1), so wherever every function exceeds 1e-9 of its K in magnitude, its
// decision is the exact one and constant: one call decides a whole such segment. Pixels
// within that tolerance of a root, and one more pixel either side, are decided by
// partForScreen itself. A row lying along a boundary makes the whole row such pixels,
// exactly as before; a typical row has at most a few dozen of them.
class PartSelector {
 public:
  // plan == nullptr: a single factorization, part 0 everywhere.
  PartSelector(const ViewPlan* plan, int width, int height)
      : mPlan(plan), mWidth(width), mHeight(height) {
    mSingle = plan == nullptr || plan->single || plan->parts.size() <= 1;
    if (mSingle) return;
    const glm::dmat4& m = plan->indexFromClip;
    const glm::dvec3 eye(plan->eyeIndex);
    double wSum = 0.0;
    for (int c = 0; c < 4; ++c) wSum += std::abs(m[c][3]);
    for (int a = 0; a < 3; ++a) {
      double sum = 0.0;
      for (int c = 0; c < 4; ++c) sum += std::abs(m[c][a]);
      mScaleG[a] = 2.0 * std::abs(plan->spacing[a]) * (sum + std::abs(eye[a]) * wSum);
    }
    mScaleW = 2.0 * wSum;
  }

  // Calls emit(begin, end, part) for consecutive runs covering [0, width) of row py.
  template <class Emit>
  void forEachRun(int py, Emit&& emit) const {
    if (mWidth <= 0) return;
    if (mSingle) {
      emit(0, mWidth, mPlan != nullptr && mPlan->parts.empty() ? -1 : 0);
      return;
    }
    const ViewPlan& plan = *mPlan;
    const double y = py + 0.5;
    const glm::dmat4& m = plan.indexFromClip;
    // P(x) = p0 + p1 x for the pixel centre x, as partForScreen's ndc = (2x / W - 1, 1 - 2y / H).
    const glm::dvec4 p1 = m[0] * (2.0 / mWidth);
    const glm::dvec4 p0 = -m[0] + m[1] * (1.0 - 2.0 * y / mHeight) + m[2] * 0.5 + m[3];
    const glm::dvec3 eye(plan.eyeIndex);
    const glm::dvec3 s = glm::abs(plan.spacing);
    const glm::dvec3 g0 = s * (glm::dvec3(p0) - eye * p0.w);
    const glm::dvec3 g1 = s * (glm::dvec3(p1) - eye * p1.w);
    constexpr double kTolerance = 1e-9;
    std::array<std::array<int, 2>, 10> zones;  // uncertain pixels [first, last]
    size_t count = 0;
    const auto addZone = [&](double alpha, double beta, double scale) {
      // Pixels whose centre x has |alpha + beta x| <= 2 tol (twice: this evaluation rounds too).
      const double tol = 2.0 * kTolerance * scale;
      double first, last;
      if (beta == 0.0) {
        if (std::abs(alpha) > tol) return;
        first = 0.0;
        last = mWidth - 1.0;
      } else {
        double x0 = (-alpha - tol) / beta, x1 = (-alpha + tol) / beta;
        if (x0 > x1) std::swap(x0, x1);
        const double limit = mWidth + 2.0;
        first = std::ceil(std::clamp(x0, -limit, limit) - 0.5) - 1.0;
        last = std::floor(std::clamp(x1, -limit, limit) - 0.5) + 1.0;
        first = std::max(first, 0.0);
        last = std::min(last, mWidth - 1.0);
        if (!(first <= last)) return;
      }
      zones[count++] = {static_cast<int>(first), static_cast<int>(last)};
    };
    for (int a = 0; a < 3; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        addZone(g0[a] - g0[b], g1[a] - g1[b], mScaleG[a] + mScaleG[b]);
        addZone(g0[a] + g0[b], g1[a] + g1[b], mScaleG[a] + mScaleG[b]);
      }
      addZone(g0[a], g1[a], mScaleG[a]);
    }
    addZone(p0.w, p1.w, mScaleW);
    std::sort(zones.begin(), zones.begin() + static_cast<std::ptrdiff_t>(count));

    int runBegin = 0, runEnd = 0, runPart = -1;
    const auto add = [&](int first, int last, int part) {  // pixels [first, last)
      if (part == runPart && first == runEnd) {
        runEnd = last;
        return;
      }
      if (runEnd > runBegin) emit(runBegin, runEnd, runPart);
      runBegin = first;
      runEnd = last;
      runPart = part;
    };
    const auto partAt = [&](int px) { return plan.partForScreen(px + 0.5, y, mWidth, mHeight); };
    int next = 0;  // pixels before it are decided
    for (size_t z = 0; z < count; ++z) {
      const int first = zones[z][0], last = zones[z][1];
      if (first > next) add(next, first, partAt(next));
      for (int px = std::max(next, first); px <= last; ++px) add(px, px + 1, partAt(px));
      next = std::max(next, last + 1);
    }
    if (next < mWidth) add(next, mWidth, partAt(next));
    if (runEnd > runBegin) emit(runBegin, runEnd, runPart);
  }

 private:
  const ViewPlan* mPlan;
  int mWidth, mHeight;
  bool mSingle = true;
  glm::dvec3 mScaleG{0.0};
  double mScaleW = 0.0;
};

struct WarpJob {
  std::array<PartWarp, kMaxParts> parts;
  size_t partCount = 0;
  const PartSelector* selector = nullptr;
  glm::vec3 background{0.0f};
  Image* out = nullptr;
  WarpFootprint* footprint = nullptr;  // nullptr: every pixel is written
  std::atomic<int64_t> sampled{0};
  // The intermediate rows run up the screen: the row blocks are handed out from the bottom.
  bool bottomUp = false;
};

// Writes every pixel of screen row py (but those the footprint says hold the background
// already); returns the pixels that sampled an image.
int64_t warpRow(const WarpJob& job, int py) {
  Image& out = *job.out;
  const int width = out.width();
  glm::vec4* row = &out.at(0, py);
  const glm::vec4 empty(job.background, 0.0f);
  const double y = py + 0.5;
  int64_t sampled = 0;
  // Outside [oldFirst, oldLast) the row holds `empty` already; the new span is the hull of
  // this frame's sampled pixels. (Two ints, not a structured binding: clang 14 cannot capture
  // one in the lambda below.)
  const std::pair<int, int> old =
      job.footprint ? job.footprint->row(py) : std::pair<int, int>(0, width);
  const int oldFirst = old.first, oldLast = old.second;
  int newFirst = width, newLast = 0;
  const auto fill = [&](int begin, int end) {
    begin = std::max(begin, oldFirst);
    end = std::min(end, oldLast);
    if (begin < end) std::fill(row + begin, row + end, empty);
  };
  job.selector->forEachRun(py, [&](int begin, int end, int part) {
    const PartWarp* p = part >= 0 && static_cast<size_t>(part) < job.partCount
                            ? &job.parts[static_cast<size_t>(part)]
                            : nullptr;
    PixelRun covered;
    if (p != nullptr)
      covered =
          coveredRun(p->intermediateFromScreen, p->image->width(), p->image->height(), width, y);
    const int first = std::max(begin, covered.begin), last = std::min(end, covered.end);
    if (first >= last) {
      fill(begin, end);
      return;
    }
    fill(begin, first);
    if (p->image->layout() == PixelLayout::kLuminanceAlpha)
      warpRun<2>(*p, y, first, last, row, job.background);
    else
      warpRun<4>(*p, y, first, last, row, job.background);
    fill(last, end);
    sampled += last - first;
    newFirst = std::min(newFirst, first);
    newLast = std::max(newLast, last);
  });
  if (job.footprint) job.footprint->row(py) = {newFirst, std::max(newFirst, newLast)};
  return sampled;
}

// Whether v falls as the screen row y grows, at the screen's centre. The pool gives each
// thread a contiguous share of the tasks (core/thread_pool.h) and compositing hands out
// intermediate rows top first (frame_renderer.cpp), so warping from the screen's bottom then
// keeps each thread on the intermediate rows it composited, still in its core's cache: 10 %
// off the two-thread warp of sw-bench's perspective rotation.
bool intermediateRowsRunUp(const PartWarp& part, const Image& out) {
  const glm::dmat3& m = part.intermediateFromScreen;
  const glm::dvec3 h = m * glm::dvec3(0.5 * out.width(), 0.5 * out.height(), 1.0);
  return m[1].y * h.z - h.y * m[1].z < 0.0;  // dv / dy times h.z^2
}

int64_t warpRows(WarpJob& job, ThreadPool* pool) {
  const int height = job.out->height();
  if (job.out->width() <= 0 || height <= 0) return 0;
  if (pool == nullptr || pool->threads() == 1) {
    int64_t sampled = 0;
    for (int py = 0; py < height; ++py) sampled += warpRow(job, py);
    return sampled;
  }
  const size_t tasks = static_cast<size_t>((height + kRowsPerTask - 1) / kRowsPerTask);
  // Captures one pointer, so std::function keeps it without allocating.
  WarpJob* shared = &job;
  const bool bottomUp = job.bottomUp;
  pool->run(tasks, [shared, bottomUp, tasks](size_t task, int) {
    const int block = static_cast<int>(bottomUp ? tasks - 1 - task : task);
    const int first = block * kRowsPerTask;
    const int last = std::min(first + kRowsPerTask, shared->out->height());
    int64_t sampled = 0;
    for (int py = first; py < last; ++py) sampled += warpRow(*shared, py);
    shared->sampled += sampled;  // an integer sum: the same in any order
  });
  return job.sampled.load();
}

// Both public warps into an image: footprint nullptr writes every pixel.
int64_t warpInto(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                 const glm::dvec3& background, Image& out, ThreadPool* pool,
                 WarpFootprint* footprint) {
  SW_CHECK_EQ(images.size(), plan.parts.size());
  SW_CHECK(plan.parts.size() <= kMaxParts);
  const PartSelector selector(&plan, out.width(), out.height());
  WarpJob job;
  for (size_t p = 0; p < plan.parts.size(); ++p)
    job.parts[p] = {glm::inverse(plan.parts[p].screenFromIntermediate), &images[p]};
  job.partCount = plan.parts.size();
  job.selector = &selector;
  job.background = glm::vec3(background);
  job.out = &out;
  job.footprint = footprint;
  job.bottomUp = plan.parts.size() == 1 && intermediateRowsRunUp(job.parts[0], out);
  return warpRows(job, pool);
}

}  // namespace

Image warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background, ThreadPool* pool) {
  Image out(width, height);
  warpPlanToScreen(plan, images, background, out, pool);
  return out;
}

void WarpFootprint::reset(const Image& image, const glm::dvec3& background) {
  mPixels = image.pixels().data();
  mWidth = image.width();
  mBackground = background;
  mRows.assign(static_cast<size_t>(image.height()), {0, image.width()});
}

int64_t warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                         const glm::dvec3& background, Image& out, ThreadPool* pool,
                         WarpFootprint& footprint) {
  if (!footprint.describes(out, background)) footprint.reset(out, background);
  return warpInto(plan, images, background, out, pool, &footprint);
}

int64_t warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                         const glm::dvec3& background, Image& out, ThreadPool* pool) {
  return warpInto(plan, images, background, out, pool, nullptr);
}

std::vector<PixelRun> partRunsOfRow(const ViewPlan& plan, int width, int height, int py) {
  std::vector<PixelRun> runs;
  PartSelector(&plan, width, height).forEachRun(py, [&](int begin, int end, int part) {
    runs.push_back({begin, end, part});
  });
  return runs;
}

PixelRun coveredRunOfRow(const Factorization& f, int imageWidth, int imageHeight, int width,
                         int py) {
  return coveredRun(glm::inverse(f.screenFromIntermediate), imageWidth, imageHeight, width,
                    py + 0.5);
}

}  // namespace sw::compositor
