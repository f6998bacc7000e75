#pragma once
// Slab compositing's view of one intermediate row (docs/shear-warp.md, "Pre-integration and
// samples between slices"): where the row meets the previous slice (front), this one (back)
// and the next. Along a ray the permuted position is linear in depth, so a point at fraction t
// of the way is (1 - t) front + t back in i, j and the near plane's half-space value. Shared by
// the scalar slab loop in shear_warp_renderer.cpp (the oracle) and slab_kernel.h.

#include <cstdint>

#include "compositor/classified_volume.h"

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

}  // namespace sw::compositor
