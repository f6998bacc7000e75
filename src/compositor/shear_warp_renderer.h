#pragma once
// Single-process perspective and parallel shear-warp (Lacroute & Levoy 1994; Schulze & Lang's
// perspective form): slices are composited front to back into the sheared intermediate
// image, then one 2D projective warp produces the screen image. This is the code the MPI
// compositor distributes: compositeRows() composites any range of intermediate rows on its
// own, reading only shared immutable state, so any partition gives a bit-identical image.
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
#include "compositor/view_factorization.h"
#include "core/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {

enum class Interpolation { kNearest, kBilinear };

struct CompositeOptions {
  Interpolation interpolation = Interpolation::kBilinear;
  // A pixel whose opacity reaches this is finished: later slices skip it. At 0.99 a pixel
  // can lose at most 0.01 of its final value.
  float earlyTermination = 0.99f;
  bool opacityCorrection = true;
  // Index-space half-space n . X + d >= 0 outside which nothing is composited (near plane;
  // see camera_matrices.h compositeHalfSpace). Unset: no such limit.
  std::optional<glm::dvec4> halfSpace;
};

struct CompositeStats {
  int64_t samples = 0;        // samples classified and composited
  int64_t skippedByRle = 0;   // footprint pixels of transparent cells, never visited
  int64_t skippedOpaque = 0;  // samples skipped because their pixel was already opaque
  void add(const CompositeStats& o) {
    samples += o.samples;
    skippedByRle += o.skippedByRle;
    skippedOpaque += o.skippedOpaque;
  }
};

class ShearWarpRenderer {
 public:
  // Keeps a reference to `volume`, which must outlive the renderer.
  ShearWarpRenderer(const volume::Volume& volume, const volume::TransferFunction& tf);

  // Rebuilds the table; classified axes are rebuilt lazily on next use.
  void setTransferFunction(const volume::TransferFunction& tf);

  // Builds (once) the classified volume for the factorization's axis. Not thread-safe
  // against itself; call before compositeRows.
  const ClassifiedVolume& prepare(const Factorization& f);

  // Composites intermediate rows [first, last) into `image` (sized f.imageWidth x
  // f.imageHeight and cleared by the caller). Thread-safe for disjoint row ranges.
  void compositeRows(const Factorization& f, const CompositeOptions& options,
                     IntermediateImage& image, int first, int last, CompositeStats* stats) const;

  size_t classifiedMemoryBytes() const;
  int builtAxes() const;
  const volume::Volume& volume() const { return mVolume; }

 private:
  const volume::Volume& mVolume;
  std::unique_ptr<TfTable> mTable;
  std::array<std::unique_ptr<ClassifiedVolume>, 3> mAxes;
};

// Inverse-mapping CPU warp: every screen pixel centre is mapped back through
// f.screenFromIntermediate and the intermediate image sampled bilinearly at that point
// (zero outside); the result is composited over `background`.
Image warpToScreen(const Factorization& f, const IntermediateImage& image, int width, int height,
                   const glm::dvec3& background);
// The same for a split view: each screen pixel samples the part its ray belongs to.
Image warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background);
// Into an existing image (every pixel is written), so a frame loop allocates nothing.
void warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                      const glm::dvec3& background, Image& out);

}  // namespace sw::compositor
