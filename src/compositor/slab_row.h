#pragma once
// Slab compositing's view of one intermediate row (docs/shear-warp.md, "Pre-integration and
// samples between slices"): where the row meets the previous slice (front), this one (back)
// and the next. Along a ray the permuted position is linear in depth, so a point at fraction t
// of the way is (1 - t) front + t back in i, j and the near plane's half-space value. Shared by
// the scalar slab loop in shear_warp_renderer.cpp (the oracle) and slab_kernel.h.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "compositor/classified_volume.h"
#include "compositor/opacity_math.h"
#include "compositor/pre_integration.h"

namespace sw::compositor {

struct SlabRow {
  struct End {
    int64_t kOriginal;
    double jf, uOrigin, inverseScale;
    double g0, gi;  // half-space value at i = 0 of this row, and per unit of i (0, 0: none)
  };
  bool hasFront = false;  // false for slice 0: its sample alone, over the lead-in
  bool hasNext = false;   // false for the last slice
  End front{}, back{}, next{};
  const ClassifiedVolume* classified = nullptr;
  int64_t ni = 0, nj = 0;
  bool bilinear = true, halfSpace = false;
  uint16_t nanIndex = 0;
};

// The part [t0, t1] of the stretch from end a (t = 0, the ray at i = ia) to end b (t = 1, at
// ib) inside the volume ([0, ni - 1] x [0, nj - 1]: i and j are linear in t) and in front of
// the near plane (so is the half-space value); empty: t0 > t1.
inline void clipStretch(const SlabRow& slab, const SlabRow::End& a, const SlabRow::End& b,
                        double ia, double ib, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const auto keep = [&](double at0, double at1, double low, double high) {
    // value(t) = at0 + t (at1 - at0) within [low, high]
    const double d = at1 - at0;
    if (d == 0.0) {
      if (!(at0 >= low && at0 <= high)) t0 = 2.0;
      return;
    }
    double lo = (low - at0) / d, hi = (high - at0) / d;
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  };
  keep(ia, ib, 0.0, static_cast<double>(slab.ni - 1));
  keep(a.jf, b.jf, 0.0, static_cast<double>(slab.nj - 1));
  if (slab.halfSpace) keep(a.g0 + a.gi * ia, b.g0 + b.gi * ib, 0.0, INFINITY);
}

// Composites slab `part` over `length` units d0 into one pixel, front to back (RGBA, or
// luminance-alpha reading channel `hue`); true once the pixel's opacity reaches `threshold`.
inline bool addSlabPart(float* pixel, int channels, bool luminance, int hue, float threshold,
                        float length, const PreIntegration::Slab& part) {
  if (!(part.extinction > 0.0f)) return false;
  float& pixelAlpha = pixel[channels - 1];
  const float weight = (1.0f - pixelAlpha) * opacityFromLogTransparency(-length * part.extinction);
  if (luminance) {
    pixel[0] += weight * part.colour[hue];
  } else {
    for (int c = 0; c < 3; ++c) pixel[c] += weight * part.colour[c];
  }
  pixelAlpha += weight;
  return pixelAlpha >= threshold;
}

}  // namespace sw::compositor
