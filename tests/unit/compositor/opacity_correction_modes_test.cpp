// Opacity correction per frame against per ray (CompositeOptions::opacityCorrection,
// docs/speed-vs-accuracy.md, "opacity correction"). Oracles, both closed forms:
// - Parallel projection: every ray has the central ray's length, so per frame is per ray, bit
//   for bit (and both differ from no correction, so the comparison can tell them apart).
// - Perspective: a sample of opacity a on a ray of per-slice length e transmits (1 - a)^(w e)
//   (w its slice weight), so a whole ray transmits T_ray = prod (1 - a_s)^(w_s e_ray) per ray
//   and T_frame = prod (1 - a_s)^(w_s e_c) with the central ray's e_c: T_frame = T_ray^r,
//   r = e_c / e_ray, exactly, whatever the volume (without early termination, which would stop
//   the two at different slices). Each intermediate pixel is one ray, so this is checked pixel
//   by pixel; e_ray comes from the ray's step (Factorization::rayStepPerSlice), e_c from the
//   ray through the image's centre, as the mode defines it. The tolerance, 1e-4, covers float
//   rounding of the bins (2e-7 a sample, opacity_tables.h) over the fog box's 64 slices.
// - The error it makes: with optical depth b (T_ray = exp(-b)), |T_frame - T_ray| =
//   |exp(-b r) - exp(-b)| <= b |r - 1| exp(-b min(1, r)) <= |r - 1| / (e min(1, r)) (x exp(-x c)
//   peaks at 1/(e c)), for every b: the bound the screen image of a fog box keeps, with r over
//   the image's rays (the warp's bilinear weights mix neighbouring rays, so the bound with the
//   image's extreme r holds for every screen pixel).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "compositor/shear_warp_renderer.h"
#include "shear_warp_test_support.h"
#include "test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

// Fog (every sample 64) at opacity 0.05 per voxel: 63 voxels deep give an optical depth of
// about 3.2, so pixels span the whole range of T without any reaching early termination.
volume::TransferFunction fogTf() {
  return volume::TransferFunction::parse("0:1:1:1:0.05,1:1:1:1:0.05", "test");
}

test::ShearWarpResult render(const volume::Volume& volume, const CameraSpec& camera,
                             OpacityCorrection correction) {
  test::ShearWarpSettings settings;
  settings.options.opacityCorrection = correction;
  settings.options.earlyTermination = test::kNoEarlyTermination;
  return test::renderShearWarp(volume, fogTf(), camera, 64, 64, settings);
}

double rayExponent(const Factorization& f, double u, double v) {
  const glm::dvec2 step = f.rayStepPerSlice(u, v);  // unit spacing: index units are voxels
  return std::sqrt(step.x * step.x + step.y * step.y + 1.0);
}

TEST(OpacityCorrectionModes, PerFrameIsPerRayInParallelProjection) {
  const volume::Volume fog = volume::makeSynthetic("fog:32x32x32", {});
  CameraSpec camera = test::perspectiveCamera({1.1, 0.7, 2.2});
  camera.projection = Projection::kParallel;
  camera.orthoHeight = 1.6;
  const Image perRay = render(fog, camera, OpacityCorrection::kPerRay).image;
  const Image perFrame = render(fog, camera, OpacityCorrection::kPerFrame).image;
  const Image off = render(fog, camera, OpacityCorrection::kOff).image;
  EXPECT_EQ(test::maxChannelDifference(perRay, perFrame), 0.0);
  EXPECT_GT(test::maxChannelDifference(perRay, off), 0.01);  // an oblique view: e well above 1
}

TEST(OpacityCorrectionModes, PerFrameTransmitsThePowerOfPerRayByTheLengthRatio) {
  const volume::Volume fog = volume::makeSynthetic("fog", {});
  const CameraSpec camera = test::perspectiveCamera({0.3, 0.2, 1.45}, glm::dvec3(0.0), 50.0);
  const test::ShearWarpResult perRay = render(fog, camera, OpacityCorrection::kPerRay);
  const test::ShearWarpResult perFrame = render(fog, camera, OpacityCorrection::kPerFrame);
  const Factorization& f = perRay.factorization();
  const double eCentre = rayExponent(f, 0.5 * f.imageWidth, 0.5 * f.imageHeight);
  double worst = 0.0, rMin = 1.0, rMax = 1.0;
  int covered = 0;
  for (int y = 0; y < f.imageHeight; ++y)
    for (int x = 0; x < f.imageWidth; ++x) {
      const double tRay = 1.0 - static_cast<double>(perRay.intermediate().alpha(x, y));
      if (tRay > 0.999) continue;  // outside the box (or grazing it): nothing to compare
      const double r = eCentre / rayExponent(f, x + 0.5, y + 0.5);
      const double tFrame = 1.0 - static_cast<double>(perFrame.intermediate().alpha(x, y));
      worst = std::max(worst, std::abs(tFrame - std::pow(tRay, r)));
      rMin = std::min(rMin, r);
      rMax = std::max(rMax, r);
      ++covered;
    }
  EXPECT_GT(covered, 1000);
  EXPECT_LT(worst, 1e-4);
  // The view is oblique enough that the modes differ: r spans well beyond float noise.
  EXPECT_LT(rMin, 0.95);
  EXPECT_GT(rMax, 1.0);

  const auto bound = [](double r) {
    return std::abs(r - 1.0) / (std::numbers::e * std::min(1.0, r));
  };
  const double screenBound = std::max(bound(rMin), bound(rMax)) + 1e-4;
  const double screenDifference = test::maxChannelDifference(perRay.image, perFrame.image);
  EXPECT_LE(screenDifference, screenBound);
  EXPECT_GT(screenDifference, 1e-3);
}

}  // namespace
}  // namespace sw::compositor
