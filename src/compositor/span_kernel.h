#pragma once
// The SIMD kernel of compositeRows (docs/performance.md): neighbouring intermediate pixels of
// one slice row composited at once, one per lane. It is written once with Google Highway
// (span_kernel.cpp) and compiled for AVX-512 (16 lanes), AVX2 (8) and SSE4 (4); at run time
// Highway picks the best of them this CPU runs, and a CPU with none of them takes the scalar
// loop alone. It does exactly what the scalar loop of shear_warp_renderer.cpp
// (compositeSample) does for each lane's pixel (the scalar loop is its oracle): the in-slice
// bilinear interpolation of the 16-bit table indices, the transfer function, the binned
// opacity correction of opacity_tables.h and front-to-back compositing, with pixels that
// reach the early-termination threshold linked out of later slices. Gathers are slow on the
// CPUs measured (perf put half the AVX2 kernel's time behind the corner gathers), so the
// corner samples come from two loads of `lanes` samples per voxel row and register permutes
// whenever the pixels span fewer than 2 lanes - 2 voxels (q >~ 0.5), and each bin entry
// (T0, L0) is one 64-bit gather; with a shade table (opacity_tables.h) intensity and opacity
// are one 64-bit gather instead of the colour, the bin entry and the cubic. It differs only
// in rounding: sample positions are stepped in float from the span's first pixel (the scalar
// loop computes each in double) and products are fused where the target has FMA (AVX2,
// AVX-512; SSE4 multiplies and adds), so an interpolated index can round to the neighbouring
// entry where the value lies within ~1e-4 of a half-integer; span_kernel_test bounds the
// resulting image difference for every target.
//
// The kernel takes the open (not yet opaque) pixels among x .. x + lanes - 1 that lie inside
// the cell run, when every such pixel's ray has a built opacity bin and the slice weighs 1;
// other lanes are left exactly as they are. Which pixels it takes depends only on the row's
// own state (and the target, fixed for a process), so any partition of the rows still gives a
// bit-identical image on a given machine. Machines that run different targets give images
// that differ within span_kernel_test's bound.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "compositor/classified_volume.h"
#include "compositor/opacity_tables.h"
#include "compositor/pixel_links.h"

namespace sw::compositor {

struct SpanRow {
  float* pixels;          // the intermediate row, RGBA or luminance-alpha (`luminance`)
  int* links;             // the row's opaque-pixel links
  const int32_t* rayBin;  // per pixel: offset of its ray's bin in the flat bin table, or -1
  const float* rayDelta;  // per pixel: e / c_b - 1
  const uint16_t* row0;   // voxel rows j0 and j0 + 1 of the slice
  const uint16_t* row1;
  float fy;
  double uOrigin, inverseScale;  // i = (x + 0.5 - uOrigin) * inverseScale
  double iBegin, iEnd;           // the run's clamp range of i
  int64_t iLast;                 // ni - 2: the last i0 with a right neighbour
  const TfEntry* colours;
  const OpacityEntry* bins;
  // The range's shade table (opacity_tables.h) where every ray shares one bin and offset and
  // the picture has one hue, else null: then intensity and opacity are one load per sample.
  const ShadeEntry* shades;
  float threshold;
  bool grey;       // r == g == b in every table entry: one colour gather instead of three
  bool luminance;  // pixels are (l, a) pairs accumulating the entries' channel `hue`
  int hue;         // 0, 1, 2: the channel a luminance row reads
};

// The widest vector the kernel uses, in float lanes (AVX-512: 16). The classified volume
// keeps 2 kSpanMaxLanes samples of padding after its last row for the corner loads.
inline constexpr size_t kSpanMaxLanes = 16;

// Whether the kernel runs on this CPU (a target above the scalar one), and its lane count
// (0 where it does not run).
bool spanKernelAvailable();
int spanKernelLanes();

// The targets the kernel is compiled for that this CPU runs, best first: Highway's target
// bit and its name ("AVX3", "AVX2", "SSE4").
struct SpanTarget {
  int64_t bits;
  const char* name;
};
std::vector<SpanTarget> spanKernelTargets();

// Tests only: the kernel runs with target `bits` (one of spanKernelTargets()) until called
// again; 0 returns to the CPU's best. Not for use while another thread composites.
void forceSpanKernelTargetForTest(int64_t bits);

// A kernel composites the open pixels of x .. last, spanKernelLanes() pixels at a time, and
// adds how many to `taken`. It returns where it stopped: past `last` when it did them all,
// else an open pixel the scalar loop must take (its ray has no opacity bin, or fewer than
// lanes pixels are left before the row's end `width`, so that every pixel and link read or
// written belongs to this row). x must be open.
using SpanKernel = int (*)(const SpanRow& row, int x, int last, int width, int64_t& taken);

// The kernel of the target chosen now (the CPU's best, or the one a test forced), or null
// where none runs. Callers fetch it once per compositing call: dispatching per run cost 3 % of
// compositeRows' instructions (callgrind).
SpanKernel spanKernel();

}  // namespace sw::compositor
