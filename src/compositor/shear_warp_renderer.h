#pragma once
// Single-process perspective and parallel shear-warp (Lacroute & Levoy 1994; Schulze & Lang's
// perspective form): slices are composited front to back into the sheared intermediate
// image, then one 2D projective warp (screen_warp.h, or the GL warp of pipes/) produces the
// screen image. This is the code the MPI compositor distributes: compositeRows() composites
// any range of intermediate rows on its own, reading only shared immutable state, so any
// partition gives a bit-identical image.
//
// Per sample: bilinear (or nearest) interpolation of the scalar inside the slice at the
// ray's sub-pixel position (post-classification, like the reference), the transfer function,
// and opacity correction 1 - (1 - a)^(delta / d0) with delta that ray's own world distance
// between slices (it varies per pixel in perspective). Each slice stands for half the gap to
// each neighbour: the domain's first and last slices weigh half, so a ray crossing the whole
// stack integrates exactly the domain's length, and the first slice of a pyramid that starts
// inside the domain also stands for the lead-in from the eye (Factorization::leadIn).

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "compositor/classified_volume.h"
#include "compositor/intermediate_image.h"
#include "compositor/opacity_tables.h"
#include "compositor/pre_integration.h"
#include "compositor/view_factorization.h"
#include "core/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {

enum class Interpolation { kNearest, kBilinear };
// kPost: one sample per slice, classified (docs/shear-warp.md). kPreIntegrated: the slab
// between neighbouring slices classified as a whole (pre_integration.h). Pre-integration and
// post with several samples a slab (CompositeOptions::sliceSamples > 1) composite slab by
// slab: the scalar loop only (no SIMD kernel, no shade table), on runs of their own
// (RunCriterion::kSlab).
enum class Classification { kPost, kPreIntegrated };

inline constexpr int kMaxSliceSamples = 64;

struct CompositeOptions;
bool compositesSlabs(const CompositeOptions& options);

// How a sample's opacity is corrected for the ray's slice-to-slice length e
// (docs/rendering-contract.md; docs/speed-vs-accuracy.md, "opacity correction"):
//   kOff       e = 1 for every ray: the TF's opacity per slice whatever the ray's length.
//   kPerFrame  one e per part of the view plan, that of the ray through the centre of the
//              part's intermediate image (the whole view's one factor when the plan has one
//              part, as from far away); exact in parallel projection, where every ray has it.
//   kPerRay    each ray's own e: the contract's correction.
enum class OpacityCorrection { kOff, kPerFrame, kPerRay };

struct CompositeOptions {
  Interpolation interpolation = Interpolation::kBilinear;
  // A pixel whose opacity reaches this is finished: later slices skip it. At 0.99 a pixel
  // can lose at most 0.01 of its final value.
  float earlyTermination = 0.99f;
  OpacityCorrection opacityCorrection = OpacityCorrection::kPerRay;
  Classification classification = Classification::kPost;
  // Samples (post) or sub-slabs (pre-integrated) per slab between neighbouring slices, so that
  // thick slices get the samples they need. 0: automatic, one per d0 of the ray's slab
  // (floor(e), e the opacity-correction exponent), at most kMaxSliceSamples, for
  // pre-integration, and the one sample per slice of the plain loop for post.
  int sliceSamples = 0;
  // Composite a vector of pixels at a time with the SIMD kernel where the CPU runs one of its
  // targets (span_kernel.h), and pre-integrated slabs with the slab kernel (slab_kernel.h);
  // false: the scalar loop alone, both kernels' oracle.
  bool simd = true;
  // Composite two channels (luminance, opacity) instead of four when the transfer function
  // has one hue (TfTable::oneHue; docs/performance.md, "the luminance path"); false: RGBA
  // always, the luminance path's oracle.
  bool luminance = true;
  // Index-space half-space n . X + d >= 0 outside which nothing is composited (near plane;
  // see camera_matrices.h compositeHalfSpace). Unset: no such limit.
  std::optional<glm::dvec4> halfSpace;
};

// What one compositing pass did, for --stats and the cost model of docs/performance.md.
// A "pixel-slice" is one intermediate pixel meeting one slice.
struct CompositeStats {
  int64_t samples = 0;        // samples classified and composited
  int64_t spanSamples = 0;    // of which by the SIMD kernel (span_kernel.h)
  int64_t skippedByRle = 0;   // footprint pixels of transparent cells, never visited
  int64_t skippedOpaque = 0;  // pixel-slices inside runs skipped because already opaque
  int64_t pixelsVisited = 0;  // pixel-slices inside non-transparent cell runs
  int64_t runsVisited = 0;    // cell runs that reached at least one pixel of the range
  int64_t sliceRows = 0;      // (slice, intermediate row) pairs that met the volume
  int64_t bytesRead = 0;      // classified samples and run records read
  void add(const CompositeStats& o) {
    samples += o.samples;
    spanSamples += o.spanSamples;
    skippedByRle += o.skippedByRle;
    skippedOpaque += o.skippedOpaque;
    pixelsVisited += o.pixelsVisited;
    runsVisited += o.runsVisited;
    sliceRows += o.sliceRows;
    bytesRead += o.bytesRead;
  }
};

// A ray's slice-to-slice world length over d0 = min(spacing) / m (the opacity-correction
// exponent, docs/performance.md) at intermediate position (u, v) of f: sqrt(di^2 + dj^2 + sk^2) /
// d0 for the ray's step (di, dj, 1) per slice (Factorization::rayStepPerSlice) in physical units.
// di depends on u alone and dj on v alone, so a loop over pixels tabulates the two squared terms.
class RayLengthTerms {
 public:
  RayLengthTerms(const Factorization& f, const glm::dvec3& spacing);
  double column(double u) const;  // di^2
  double row(double v) const;     // dj^2
  float exponent(double columnTerm, double rowTerm) const;

 private:
  const Factorization& mF;
  double mSi, mSj, mSk, mMinSpacing;
};
float rayLengthExponent(const Factorization& f, const glm::dvec3& spacing, double u, double v);

class ShearWarpRenderer {
 public:
  // Keeps a reference to `volume`, which must outlive the renderer.
  ShearWarpRenderer(const volume::Volume& volume, const volume::TransferFunction& tf);

  // Rebuilds the table; classified axes are rebuilt lazily on next use.
  void setTransferFunction(const volume::TransferFunction& tf);

  // Builds (once) the classified volume for the factorization's axis and the opacity
  // tables for its ray lengths (and, for pre-integration, that axis's slab runs and the
  // integral tables). Not thread-safe against itself; call before compositeRows.
  const ClassifiedVolume& prepare(const Factorization& f,
                                  const CompositeOptions& options = CompositeOptions{});

  // The layout compositeRows writes with these options: luminance-alpha for a one-hue
  // transfer function unless options.luminance is off, else RGBA; and the tint the image
  // carries (white for RGBA).
  PixelLayout intermediateLayout(const CompositeOptions& options) const;
  glm::vec3 intermediateTint(const CompositeOptions& options) const;

  // Composites intermediate rows [first, last) into `image` (sized f.imageWidth x
  // f.imageHeight in intermediateLayout(options) and cleared by the caller). Thread-safe for
  // disjoint row ranges.
  void compositeRows(const Factorization& f, const CompositeOptions& options,
                     IntermediateImage& image, int first, int last, CompositeStats* stats) const;

  size_t classifiedMemoryBytes() const;
  int builtAxes() const;
  // The classified copy for views along `axis`, or null while no view has used that axis.
  // The classified copy of an axis, of the post runs or of the slab runs (compositesSlabs).
  const ClassifiedVolume* classifiedAxis(int axis, bool slabs = false) const {
    return (slabs ? mSlabAxes : mAxes)[static_cast<size_t>(axis)].get();
  }
  // The TF table, and the pre-integration tables: their size once built, else (for a frame
  // about to build them, withPreIntegration) what they will take.
  size_t tableMemoryBytes(bool withPreIntegration = false) const {
    const size_t pre = mPreIntegration ? mPreIntegration->memoryBytes()
                       : withPreIntegration
                           ? PreIntegration::memoryBytesFor(static_cast<size_t>(mTable->size))
                           : 0;
    return mTable->memoryBytes() + pre;
  }
  // Colour channels classification gathers per sample: 1 when the transfer function is grey
  // or composited as luminance-alpha (the kernel reads one channel), 3 otherwise.
  int classifiedColourChannels(const CompositeOptions& options) const {
    return mTable->grey || intermediateLayout(options) == PixelLayout::kLuminanceAlpha ? 1 : 3;
  }
  // Entries of the transfer-function table (sized to the volume's sample type).
  int tableEntries() const { return mTable->size; }
  const volume::Volume& volume() const { return mVolume; }

 private:
  const volume::Volume& mVolume;
  std::unique_ptr<TfTable> mTable;
  std::unique_ptr<OpacityTables> mOpacity;  // bins for the ray lengths views needed so far
  std::array<std::unique_ptr<ClassifiedVolume>, 3> mAxes;
  std::array<std::unique_ptr<ClassifiedVolume>, 3> mSlabAxes;  // RunCriterion::kSlab
  std::unique_ptr<PreIntegration> mPreIntegration;
};

}  // namespace sw::compositor
