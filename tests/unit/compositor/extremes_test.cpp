// The extremes of docs/shear-warp.md that the other files do not sweep: the eye approaching
// a face from 10 voxels to 1e-6 voxels (and just crossing it), and the lazy per-axis
// classification. Oracles: finiteness and bounded sizes by construction, the reference ray
// caster for the images (thresholds below the measured PSNR, see each comment), and the
// renderer's own counters for which axes were built.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference/image_metrics.h"
#include "shear_warp_test_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

TEST(ShearWarpExtremes, EyeApproachingAFaceStaysFiniteAndAccurate) {
  // Marschner-Lobb has material right up to the faces, so the slices next to the eye matter.
  const volume::Volume volume = volume::makeSynthetic("marschner-lobb", volume::LoadOptions{});
  const volume::TransferFunction tf =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:0.2:0.3:1:0.05,0.6:1:0.8:0.3:0.2,1:1:1:1:0.5");
  const double voxel = volume.worldScale();
  const double face = 0.5 * static_cast<double>(volume.dims().z - 1) * voxel;  // last slice
  for (double distance : {10.0, 1.0, 1e-2, 1e-4, 1e-6, -1e-6}) {
    CameraSpec camera;
    camera.eye = {0.05, 0.03, face + distance * voxel};
    camera.center = {0.05, 0.03, -1.0};
    camera.fovyDeg = 100.0;
    const auto result = test::renderShearWarp(volume, tf, camera, 96, 96);
    for (const compositor::Factorization& f : result.plan.parts) {
      EXPECT_TRUE(std::isfinite(f.sliceScale(0.0))) << distance;
      // The pyramid's rays form a square of side 2 q D_ref around the eye's projection, so
      // the image stays bounded however close the eye comes (D_ref <= the volume's depth).
      EXPECT_LE(f.imageWidth, 4 * 41 + 8) << distance;
      EXPECT_LE(f.imageHeight, 4 * 41 + 8) << distance;
    }
    for (const glm::vec4& p : result.image.pixels())
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c])) << distance;
    const Image reference = test::renderReference(volume, tf, camera, 96, 96);
    const reference::ImageComparison cmp = reference::compareImages(reference, result.image);
    std::printf("distance %g voxels: %zu parts, PSNR %.2f dB, SSIM %.4f\n", distance,
                result.plan.parts.size(), cmp.psnr, cmp.ssim);
    // Measured 39.8 to 41.1 dB over this sweep (slices seen at grazing angles limit it, as
    // at any face). Without the cap on front-slice magnification the far slices starve and
    // it falls to 20-21 dB from 1 voxel inwards (measured), so 38 dB guards the cap; single
    // slice errors are the slice oracle's job, they move this PSNR by under 2 dB.
    EXPECT_GT(cmp.psnr, 38.0) << distance;
  }
}

TEST(ShearWarpExtremes, ClassifiesOnlyTheAxesViewsUseAndRebuildsOnANewTf) {
  const volume::Volume volume = volume::makeSynthetic("sphere:24x20x16", volume::LoadOptions{});
  compositor::ShearWarpRenderer renderer(volume, volume::TransferFunction::ramp());
  EXPECT_EQ(renderer.builtAxes(), 0);
  EXPECT_EQ(renderer.classifiedMemoryBytes(), 0u);
  CameraSpec front;
  front.eye = {0.0, 0.0, 2.8};
  for (const auto& f : test::planFor(volume, front, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1) << "a view along z needs only the z encoding";
  const size_t oneAxis = renderer.classifiedMemoryBytes();
  EXPECT_GT(oneAxis, 0u);
  CameraSpec nearlyFront = front;
  nearlyFront.eye = {0.1, 0.05, 2.8};
  for (const auto& f : test::planFor(volume, nearlyFront, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1) << "the cached encoding is reused";
  CameraSpec side;
  side.projection = Projection::kParallel;
  side.eye = {3.0, 0.1, 0.0};
  for (const auto& f : test::planFor(volume, side, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 2);
  EXPECT_GT(renderer.classifiedMemoryBytes(), oneAxis);
  renderer.setTransferFunction(volume::TransferFunction::parse("0:1:0:0:0,1:1:0:0:0.5"));
  EXPECT_EQ(renderer.builtAxes(), 0) << "a new TF invalidates every encoding";
  for (const auto& f : test::planFor(volume, front, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1);
}

}  // namespace
}  // namespace sw
