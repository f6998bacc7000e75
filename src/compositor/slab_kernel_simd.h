#pragma once
// The vector path of the slab kernel (slab_kernel.h): neighbouring open pixels of one cell run,
// one per lane, in the common case, written once with Google Highway (slab_kernel_simd.cpp) and
// dispatched at run time like span_kernel.h (AVX-512: 16 lanes, AVX2: 8, SSE4: 4). A lane takes
// its pixel when the stretch from the previous slice has one sub-slab, both its ends are inside
// every bound (so the clip is [0, 1]: slab_kernel.h) and the front end's index is in the
// SlabSampleCache; it then does what the scalar slab kernel does to that pixel with the same
// operations in the same order: the back end's position in double, its four corners, the
// bilinear index in float (no fused products: the file is compiled with -ffp-contract=off), the
// slab table in double from PreIntegration's prefix sums, opacity_math.h's 1 - e^y, the
// front-to-back step and the early-termination test of addSlabPart, and the cache update. The
// image is therefore bit for bit the scalar slab kernel's (slab_kernel_simd_test). Lanes it does
// not take, and the exit stretch of a ray that leaves the volume before the next slice, are left
// to the scalar code of slab_kernel.cpp.
//
// Why doubles and not a float copy of the prefix sums: T(n) reaches 1e4 per opaque entry and
// about 7.5e4 over a ramp of 65535 entries, where a float's step is 0.008, while a slab between
// neighbouring entries of a faint TF spans a depth of 1e-4 or less: the difference of two float
// sums would lose all of it. A per-frame 2D table does not fit either (4081^2 entries for uint8
// data). Gathering the doubles costs one 64-bit gather per sum and end, as many gathers as a
// float pair (value and compensation) would, and keeps the scalar's arithmetic exactly.

#include <cstdint>

namespace sw::compositor {

// One slice row's view for the vector path: the scalar kernel's SlabKernelRow and setup,
// flattened to what the lanes read.
struct SlabLanes {
  float* out;  // the intermediate row: RGBA, or (l, a) pairs (`luminance`)
  int* links;
  const float* rayExponent;
  float* cacheIndex;  // the row's SlabSampleCache
  int32_t* cacheSlice;
  // The back end's voxel rows j0, j0 + 1 (stride ni) at height fy, and its i of pixel x:
  // (x + 0.5 - uOrigin) inverseScale.
  const uint16_t* row0;
  const uint16_t* row1;
  float fy;
  double uOrigin, inverseScale;
  int32_t iLast;  // ni - 2
  int32_t nanIndex;
  int32_t sliceFront, sliceBack;  // the cache's slice of the front end, and the back end's
  bool oneSubSlab;                // sliceSamples == 1; else (auto) a lane needs e < 2
  const double* extinction;       // PreIntegration's T(n) and K(n) (3 doubles per n)
  const double* colour;
  const float* tau;      // tau_i as float (a = b)
  const float* entries;  // the TF table as 4 floats per entry: red, green, blue, log T
  float threshold;
  bool luminance;
  int hue;
};

// What a window did, one bit per lane (bit k: pixel s + k): `active`, the lanes it composited
// (and whose cache it updated); `finished`, those it linked out; `fallback`, the open pixels of
// [first, last] it left to the scalar kernel.
struct SlabWindow {
  uint32_t active, finished, fallback;
};

// Composites the lanes of the window of slabWindowLanes() pixels from s whose pixel is open
// and in [first, last]. Every pixel of the window must lie in the row.
using SlabWindowKernel = SlabWindow (*)(const SlabLanes& lanes, int s, int first, int last);

// The kernel of Highway's chosen target (the CPU's best, or the one a test forced), or null
// where none runs; and its lane count (0: none).
SlabWindowKernel slabWindowKernel();
int slabWindowLanes();

}  // namespace sw::compositor
