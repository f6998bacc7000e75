#pragma once
// The fast slab path of pre-integrated compositing (docs/shear-warp.md, "Pre-integration and
// samples between slices"): what compositeSlabSample in shear_warp_renderer.cpp (the scalar
// slab loop, kept as this kernel's oracle: CompositeOptions::simd = false) does to a pixel,
// over a whole cell run, without the work the profile found it repeating:
//
// - The sample at a stretch's front end (t = 0) is the previous slice's back-end sample
//   (t = 1) of the same pixel: the ray of an intermediate pixel meets every slice at that
//   pixel, and both come from the same SlabRow::End. The kernel keeps each pixel's back-end
//   index for the next slice (SlabSampleCache), so a stretch of one sub-slab takes one
//   bilinear sample instead of two. The back end is sampled at the End's own (i, j), where
//   the oracle takes ia + 1 (ib - ia): the cached value is then exactly what the front end
//   would compute, and the image differs from the oracle's by position rounding (an index
//   that rounds to the neighbouring TF entry; slab_kernel_test bounds it).
// - Clipping a stretch to the volume and the near plane costs up to six divisions; where both
//   ends are inside every bound the clip is [0, 1] exactly (the bounds are convex in t, and
//   (high - a0) / (a1 - a0) >= 1 in floating point when a1 <= high), so the kernel tests the
//   ends first. The same test decides, without dividing, whether the ray leaves the volume
//   before the next slice.
//
// - Neighbouring pixels in the common case (one sub-slab, both ends inside, the front end
//   cached) go a vector at a time (slab_kernel_simd.h), with the same arithmetic: the image is
//   bit for bit the one this kernel gives one pixel at a time (forceScalarSlabKernelForTest).
//
// Only pre-integrated slabs take this path; post-classified samples between slices
// (--slice-samples K with post) stay on the scalar loop.

#include <cstdint>

#include "compositor/classified_volume.h"
#include "compositor/pre_integration.h"
#include "compositor/slab_row.h"

namespace sw::compositor {

// Per pixel of one intermediate row: the index (as a float, -1 on NaN) of the slice
// `slice[x]` at the pixel's ray, as the kernel last sampled it at a stretch's back end.
struct SlabSampleCache {
  float* index;
  int32_t* slice;  // -1: nothing cached
};

// What every row of one compositeRows call shares.
struct SlabKernelSetup {
  const TfEntry* colours;
  const PreIntegration* pre;
  int sliceSamples;  // CompositeOptions::sliceSamples
  float threshold;
  bool luminance;
  int channels, hue;
};

// One slice row: the slab ends, the row's output and links, and for slice 0 (no front) the
// slice's own sample over the lead-in, as the scalar loop takes it.
struct SlabKernelRow {
  const SlabRow* slab;
  float* out;
  int* links;
  const float* rayExponent;
  SlabSampleCache cache;
  int32_t sliceIndex;  // ks of the back end
  float slabWeight;    // the lead-in of slice 0 (SliceGeometry::slabWeight)
  const uint16_t* row0;
  const uint16_t* row1;
  float fy;
  double uOrigin, inverseScale;
  int64_t iLast;
};

// Composites the open pixels x0 .. x1 of one cell run [iBegin, iEnd] of the row; finished
// pixels are linked out. Returns the pixels processed; adds the samples taken to `samples`.
int compositeSlabRun(const SlabKernelRow& row, const SlabKernelSetup& setup, int x0, int x1,
                     double iBegin, double iEnd, int64_t& samples);

// Tests only, not while another thread composites: with `scalar`, every pixel one at a time
// (the vector path's oracle) until called again with false.
void forceScalarSlabKernelForTest(bool scalar);
// Tests only: the pixels the vector path composited since the previous call (summed over
// threads); counting starts with the first call.
int64_t slabVectorPixelsForTest();

}  // namespace sw::compositor
