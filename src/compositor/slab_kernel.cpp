#include "compositor/slab_kernel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <utility>

#include "compositor/opacity_math.h"
#include "compositor/pixel_links.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/slab_kernel_simd.h"

namespace sw::compositor {

namespace {

// Cell i0 of voxel rows row0, row1 at (fx, fy): the bilinear interpolation of its four table
// indices, or the nearest corner's index (the scalar loop's cellSample, the same arithmetic).
inline float cellSample(const uint16_t* row0, const uint16_t* row1, int64_t i0, float fx, float fy,
                        bool bilinear) {
  if (!bilinear) return static_cast<float>((fy < 0.5f ? row0 : row1)[fx < 0.5f ? i0 : i0 + 1]);
  const float top = static_cast<float>(row0[i0]) +
                    fx * (static_cast<float>(row0[i0 + 1]) - static_cast<float>(row0[i0]));
  const float bottom = static_cast<float>(row1[i0]) +
                       fx * (static_cast<float>(row1[i0 + 1]) - static_cast<float>(row1[i0]));
  return top + fy * (bottom - top);
}

// The table index (before rounding) at permuted (i, j) of slice k, clamped into the slice, or
// -1 where a corner it reads is NaN.
inline float bilinearIndex(const SlabRow& slab, int64_t k, double i, double j) {
  i = std::clamp(i, 0.0, static_cast<double>(slab.ni - 1));
  j = std::clamp(j, 0.0, static_cast<double>(slab.nj - 1));
  const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(i), slab.ni - 2);
  const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(j), slab.nj - 2);
  const uint16_t* r0 = slab.classified->row(k, j0);
  const uint16_t* r1 = r0 + slab.ni;
  const uint16_t nan = slab.nanIndex;
  if (r0[i0] == nan || r0[i0 + 1] == nan || r1[i0] == nan || r1[i0 + 1] == nan) return -1.0f;
  return cellSample(r0, r1, i0, static_cast<float>(i - static_cast<double>(i0)),
                    static_cast<float>(j - static_cast<double>(j0)), slab.bilinear);
}

// Whether the ray's point at `end` (its i there) is inside the volume and in front of the near
// plane: the values RayStretch::clip bounds, computed with the same expressions.
inline bool inside(const SlabRow& slab, const SlabRow::End& end, double i) {
  return i >= 0.0 && i <= static_cast<double>(slab.ni - 1) && end.jf >= 0.0 &&
         end.jf <= static_cast<double>(slab.nj - 1) &&
         (!slab.halfSpace || end.g0 + end.gi * i >= 0.0);
}

// Pixel x's ray's i where it meets `end`.
inline double iOf(const SlabRow::End& end, int x) {
  return (x + 0.5 - end.uOrigin) * end.inverseScale;
}

// One stretch of a pixel's ray: end a (t = 0) to end b (t = 1), the ray's i at each, and the
// slice index ks of each end (for the cache).
struct Stretch {
  const SlabRow::End* a;
  const SlabRow::End* b;
  double ia, ib;
  int32_t sliceA, sliceB;

  // For stretches with an end outside (slab_row.h).
  void clip(const SlabRow& slab, double& t0, double& t1) const {
    clipStretch(slab, *a, *b, ia, ib, t0, t1);
  }

  // Trilinear at t, as RayStretch::indexAt, except that t = 0 and t = 1 sample the ends' own
  // (i, j): the values the cache holds.
  float indexAt(const SlabRow& slab, double t) const {
    if (t == 0.0) return bilinearIndex(slab, a->kOriginal, ia, a->jf);
    if (t == 1.0) return bilinearIndex(slab, b->kOriginal, ib, b->jf);
    const double i = ia + t * (ib - ia), j = a->jf + t * (b->jf - a->jf);
    const float front = bilinearIndex(slab, a->kOriginal, i, j);
    const float back = bilinearIndex(slab, b->kOriginal, i, j);
    if (front < 0.0f || back < 0.0f) return -1.0f;
    const float w = static_cast<float>(t);
    return (1.0f - w) * front + w * back;
  }
};

// The scalar loop's SlabPixel: front-to-back compositing of classified slabs into one pixel.
struct Pixel {
  float* pixel;
  const SlabKernelSetup& setup;
  bool add(float length, const PreIntegration::Slab& part) const {
    return addSlabPart(pixel, setup.channels, setup.luminance, setup.hue, setup.threshold, length,
                       part);
  }
};

// Pixel x's stretch, clipped, in `count` sub-slabs each classified between its ends. The front
// end's sample comes from the cache when it holds end a at this pixel; the back end's goes
// into it. True once the pixel is finished.
[[gnu::always_inline]] inline bool compositeStretch(const SlabKernelRow& row,
                                                    const SlabKernelSetup& setup,
                                                    const Stretch& ray, const Pixel& out, int x,
                                                    float e, int count, int64_t& samples) {
  const SlabRow& slab = *row.slab;
  double t0 = 0.0, t1 = 1.0;
  if (!(inside(slab, *ray.a, ray.ia) && inside(slab, *ray.b, ray.ib))) {
    ray.clip(slab, t0, t1);
    if (!(t0 < t1)) return false;
  }
  const float length = e * static_cast<float>(t1 - t0) / static_cast<float>(count);
  float previous;
  if (t0 == 0.0 && row.cache.slice[x] == ray.sliceA) {
    previous = row.cache.index[x];
  } else {
    previous = ray.indexAt(slab, t0);
    ++samples;
  }
  for (int n = 1; n <= count; ++n) {
    const double t = n == count ? t1 : t0 + (t1 - t0) * (static_cast<double>(n) / count);
    const float next = ray.indexAt(slab, t);
    ++samples;
    if (t == 1.0) {
      row.cache.index[x] = next;
      row.cache.slice[x] = ray.sliceB;
    }
    const float a = previous >= 0.0f ? previous : next, b = next >= 0.0f ? next : previous;
    previous = next;
    if (a >= 0.0f && out.add(length, setup.pre->slab(static_cast<uint16_t>(a + 0.5f),
                                                     static_cast<uint16_t>(b + 0.5f))))
      return true;
  }
  return false;
}

// Slice 0's sample over the lead-in: the slice row's bilinear sample at pixel x, rounded, as
// the scalar loop's sampleIndexAt takes it.
uint16_t leadInIndex(const SlabKernelRow& row, bool bilinear, int x, double iBegin, double iEnd) {
  const double iFloat = std::clamp((x + 0.5 - row.uOrigin) * row.inverseScale, iBegin, iEnd);
  const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(iFloat), row.iLast);
  const float fx = static_cast<float>(iFloat - static_cast<double>(i0));
  const float value = cellSample(row.row0, row.row1, i0, fx, row.fy, bilinear);
  return static_cast<uint16_t>(bilinear ? value + 0.5f : value);
}

// The stretch from this slice to the next where the ray leaves the volume before it, from
// pixel x's i at this slice; true once the pixel is finished.
[[gnu::always_inline]] inline bool compositeExit(const SlabKernelRow& row,
                                                 const SlabKernelSetup& setup, const Pixel& out,
                                                 int x, float e, int count, double ib,
                                                 int64_t& samples) {
  const SlabRow& slab = *row.slab;
  if (!slab.hasNext) return false;
  // Where the ray is still inside at the next slice, that slice composites the rest.
  const Stretch ray{&slab.back,        &slab.next,     ib,
                    iOf(slab.next, x), row.sliceIndex, row.sliceIndex + 1};
  if (inside(slab, slab.next, ray.ib)) return false;
  double t0, t1;
  ray.clip(slab, t0, t1);
  return t1 < 1.0 && compositeStretch(row, setup, ray, out, x, e, count, samples);
}

int subSlabs(const SlabKernelSetup& setup, float e) {
  return setup.sliceSamples > 0 ? setup.sliceSamples
                                : std::clamp(static_cast<int>(e), 1, kMaxSliceSamples);
}

Pixel pixelOf(const SlabKernelRow& row, const SlabKernelSetup& setup, int x) {
  return {row.out + static_cast<size_t>(x) * static_cast<size_t>(setup.channels), setup};
}

// compositeSlabSample's steps for one pixel; true once it is finished.
[[gnu::always_inline]] inline bool compositePixel(const SlabKernelRow& row,
                                                  const SlabKernelSetup& setup, int x,
                                                  double iBegin, double iEnd, int64_t& samples) {
  const SlabRow& slab = *row.slab;
  const Pixel out = pixelOf(row, setup, x);
  const float e = row.rayExponent[x];
  const int count = subSlabs(setup, e);
  const double ib = iOf(slab.back, x);
  if (!slab.hasFront) {
    ++samples;
    if (row.slabWeight > 0.0f) {
      const TfEntry& t = setup.colours[leadInIndex(row, slab.bilinear, x, iBegin, iEnd)];
      if (out.add(e * row.slabWeight, {-t.logTransparency, glm::vec3(t.red, t.green, t.blue)}))
        return true;
    }
  } else {
    const Stretch ray{&slab.front, &slab.back,         iOf(slab.front, x),
                      ib,          row.sliceIndex - 1, row.sliceIndex};
    if (compositeStretch(row, setup, ray, out, x, e, count, samples)) return true;
  }
  return compositeExit(row, setup, out, x, e, count, ib, samples);
}

// The first x of [lo, hi + 1] where the non-decreasing predicate `holds` is true (hi + 1:
// none), walked from `guess`: exact whatever the guess, and one or two steps from a close one.
template <class Holds>
int firstWhere(const Holds& holds, double guess, int lo, int hi) {
  if (!(guess >= lo)) guess = lo;  // also NaN
  if (guess > hi + 1) guess = hi + 1;
  int x = static_cast<int>(std::ceil(guess));
  while (x > lo && holds(x - 1)) --x;
  while (x <= hi && !holds(x)) ++x;
  return x;
}

struct PixelRange {
  int lo, hi;  // empty: lo > hi
};

// The pixels of [x0, x1] where the ray's point at `end` is inside every bound, exactly as
// inside() decides: i is non-decreasing in x in floating point (inverseScale > 0: every
// rounding is monotonic), and so is each of inside()'s comparisons or its negation, so each
// bounds the pixels on one side. The guesses solve them in exact arithmetic.
PixelRange insideRange(const SlabRow& slab, const SlabRow::End& end, int x0, int x1) {
  const PixelRange none{x0, x0 - 1};
  if (!(end.jf >= 0.0 && end.jf <= static_cast<double>(slab.nj - 1)) || !(end.inverseScale > 0.0))
    return none;
  const auto pixelOfI = [&end](double i) { return i / end.inverseScale + end.uOrigin - 0.5; };
  const double iHigh = static_cast<double>(slab.ni - 1);
  PixelRange r{x0, x1};
  r.lo =
      std::max(r.lo, firstWhere([&](int x) { return iOf(end, x) >= 0.0; }, pixelOfI(0.0), x0, x1));
  r.hi = std::min(
      r.hi,
      firstWhere([&](int x) { return !(iOf(end, x) <= iHigh); }, pixelOfI(iHigh), x0, x1) - 1);
  if (slab.halfSpace) {
    const auto front = [&](int x) { return end.g0 + end.gi * iOf(end, x) >= 0.0; };
    if (end.gi > 0.0) {
      r.lo = std::max(r.lo, firstWhere(front, pixelOfI(-end.g0 / end.gi), x0, x1));
    } else if (end.gi < 0.0) {
      r.hi = std::min(
          r.hi,
          firstWhere([&](int x) { return !front(x); }, pixelOfI(-end.g0 / end.gi), x0, x1) - 1);
    } else if (!front(x0)) {
      return none;
    }
  }
  return r;
}

std::atomic<bool> gScalarOnly{false};
std::atomic<bool> gCounting{false};
std::atomic<int64_t> gVectorPixels{0};

// The vector path's view of the row (slab_kernel_simd.h).
SlabLanes lanesOf(const SlabKernelRow& row, const SlabKernelSetup& setup) {
  const SlabRow& slab = *row.slab;
  const double jf = slab.back.jf;  // inside: the clamp of bilinearIndex changes nothing
  const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(jf), slab.nj - 2);
  const uint16_t* row0 = slab.classified->row(slab.back.kOriginal, j0);
  const PreIntegration& pre = *setup.pre;
  return {row.out,
          row.links,
          row.rayExponent,
          row.cache.index,
          row.cache.slice,
          row0,
          row0 + slab.ni,
          static_cast<float>(jf - static_cast<double>(j0)),
          slab.back.uOrigin,
          slab.back.inverseScale,
          static_cast<int32_t>(slab.ni - 2),
          slab.nanIndex,
          row.sliceIndex - 1,
          row.sliceIndex,
          setup.sliceSamples == 1,
          pre.extinctionSums(),
          pre.colourSums(),
          pre.tau(),
          reinterpret_cast<const float*>(pre.entries()),
          setup.threshold,
          setup.luminance,
          setup.hue};
}

// The pixels [x0, x1] one at a time.
int compositeScalar(const SlabKernelRow& row, const SlabKernelSetup& setup, int x0, int x1,
                    double iBegin, double iEnd, int64_t& samples) {
  int processed = 0;
  int* links = row.links;
  for (int x = firstOpenAtOrAfter(links, x0); x <= x1; x = firstOpenAtOrAfter(links, x + 1)) {
    ++processed;
    if (compositePixel(row, setup, x, iBegin, iEnd, samples)) links[x] = x + 1;
  }
  return processed;
}

// After a window: the scalar kernel for the pixels it left, and the exit stretch of the rays
// it composited that leave the volume before the next slice (outside `stays`).
void finishWindow(const SlabKernelRow& row, const SlabKernelSetup& setup, int s,
                  const SlabWindow& w, PixelRange stays, double iBegin, double iEnd,
                  int64_t& samples) {
  for (uint32_t bits = w.fallback; bits != 0; bits &= bits - 1) {
    const int x = s + __builtin_ctz(bits);
    if (compositePixel(row, setup, x, iBegin, iEnd, samples)) row.links[x] = x + 1;
  }
  if (!row.slab->hasNext) return;
  for (uint32_t bits = w.active & ~w.finished; bits != 0; bits &= bits - 1) {
    const int x = s + __builtin_ctz(bits);
    if (x >= stays.lo && x <= stays.hi) continue;
    const float e = row.rayExponent[x];
    if (compositeExit(row, setup, pixelOf(row, setup, x), x, e, subSlabs(setup, e),
                      iOf(row.slab->back, x), samples))
      row.links[x] = x + 1;
  }
}

}  // namespace

int compositeSlabRun(const SlabKernelRow& row, const SlabKernelSetup& setup, int x0, int x1,
                     double iBegin, double iEnd, int64_t& samples) {
  const SlabRow& slab = *row.slab;
  const SlabWindowKernel kernel = slab.hasFront && slab.bilinear && setup.sliceSamples <= 1 &&
                                          !gScalarOnly.load(std::memory_order_relaxed)
                                      ? slabWindowKernel()
                                      : nullptr;
  const int lanes = kernel ? slabWindowLanes() : 0;
  if (!kernel || x1 - lanes + 1 < 0)
    return compositeScalar(row, setup, x0, x1, iBegin, iEnd, samples);
  const PixelRange front = insideRange(slab, slab.front, x0, x1);
  const PixelRange back = insideRange(slab, slab.back, x0, x1);
  const PixelRange vector{std::max(front.lo, back.lo), std::min(front.hi, back.hi)};
  if (vector.lo > vector.hi) return compositeScalar(row, setup, x0, x1, iBegin, iEnd, samples);
  const PixelRange stays = slab.hasNext ? insideRange(slab, slab.next, x0, x1) : PixelRange{x0, x1};
  const SlabLanes view = lanesOf(row, setup);
  int processed = 0;
  int64_t vectorPixels = 0;
  int* links = row.links;
  int x = firstOpenAtOrAfter(links, x0);
  while (x <= x1) {
    if (x < vector.lo || x > vector.hi) {
      ++processed;
      if (compositePixel(row, setup, x, iBegin, iEnd, samples)) links[x] = x + 1;
      x = firstOpenAtOrAfter(links, x + 1);
      continue;
    }
    // Every pixel of the window lies in the row: it ends at x1 at the latest.
    const int s = std::min(x, x1 - lanes + 1);
    const SlabWindow w = kernel(view, s, x, vector.hi);
    const int taken = __builtin_popcount(w.active);
    processed += taken + __builtin_popcount(w.fallback);
    samples += taken;  // the back end's: the front end's came from the cache
    vectorPixels += taken;
    finishWindow(row, setup, s, w, stays, iBegin, iEnd, samples);
    x = firstOpenAtOrAfter(links, std::min(s + lanes, vector.hi + 1));
  }
  if (gCounting.load(std::memory_order_relaxed))
    gVectorPixels.fetch_add(vectorPixels, std::memory_order_relaxed);
  return processed;
}

void forceScalarSlabKernelForTest(bool scalar) { gScalarOnly.store(scalar); }

int64_t slabVectorPixelsForTest() {
  gCounting.store(true);
  return gVectorPixels.exchange(0);
}

}  // namespace sw::compositor
