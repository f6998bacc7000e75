#include "compositor/slab_kernel.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "compositor/opacity_math.h"
#include "compositor/pixel_links.h"
#include "compositor/shear_warp_renderer.h"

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

// compositeSlabSample's steps for one pixel; true once it is finished.
[[gnu::always_inline]] inline bool compositePixel(const SlabKernelRow& row,
                                                  const SlabKernelSetup& setup, int x,
                                                  double iBegin, double iEnd, int64_t& samples) {
  const SlabRow& slab = *row.slab;
  const Pixel out{row.out + static_cast<size_t>(x) * static_cast<size_t>(setup.channels), setup};
  const float e = row.rayExponent[x];
  const int count = setup.sliceSamples > 0 ? setup.sliceSamples
                                           : std::clamp(static_cast<int>(e), 1, kMaxSliceSamples);
  const auto iOf = [x](const SlabRow::End& end) {
    return (x + 0.5 - end.uOrigin) * end.inverseScale;
  };
  const double ib = iOf(slab.back);
  if (!slab.hasFront) {
    ++samples;
    if (row.slabWeight > 0.0f) {
      const TfEntry& t = setup.colours[leadInIndex(row, slab.bilinear, x, iBegin, iEnd)];
      if (out.add(e * row.slabWeight, {-t.logTransparency, glm::vec3(t.red, t.green, t.blue)}))
        return true;
    }
  } else {
    const Stretch ray{&slab.front, &slab.back,         iOf(slab.front),
                      ib,          row.sliceIndex - 1, row.sliceIndex};
    if (compositeStretch(row, setup, ray, out, x, e, count, samples)) return true;
  }
  if (!slab.hasNext) return false;
  // Where the ray is still inside at the next slice, that slice composites the rest.
  const Stretch ray{&slab.back, &slab.next, ib, iOf(slab.next), row.sliceIndex, row.sliceIndex + 1};
  if (inside(slab, slab.next, ray.ib)) return false;
  double t0, t1;
  ray.clip(slab, t0, t1);
  return t1 < 1.0 && compositeStretch(row, setup, ray, out, x, e, count, samples);
}

}  // namespace

int compositeSlabRun(const SlabKernelRow& row, const SlabKernelSetup& setup, int x0, int x1,
                     double iBegin, double iEnd, int64_t& samples) {
  int processed = 0;
  int* links = row.links;
  for (int x = firstOpenAtOrAfter(links, x0); x <= x1; x = firstOpenAtOrAfter(links, x + 1)) {
    ++processed;
    if (compositePixel(row, setup, x, iBegin, iEnd, samples)) links[x] = x + 1;
  }
  return processed;
}

}  // namespace sw::compositor
