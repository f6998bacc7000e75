// ch2.nii.gz (Debian mricron-data, MRI 181x217x181) through shear-warp from every kind of
// view the issue lists, against the reference ray caster. brainsmall.den has its own cases in
// shear_warp_accuracy_test.cpp. The error is the method's one-sample-per-slice approximation.
// Two PSNRs are asserted (reference/image_metrics.h): over the whole image, and masked to the
// pixels either renderer drew (alpha > 0.01), which the black background around the head
// cannot inflate (whole-image PSNR of the fov150 view is 59 dB because the head covers a few
// pixels; masked it is 40 dB, like the others). Both thresholds sit 2 dB under the values
// measured here at 96x96 (printed by the test): 2 dB lets the squared error grow by a factor
// 1.58, room for a different compiler or SIMD path (which change these images by float
// rounding only) while an error of the method's own size still fails. Measured (PSNR / masked):
// front 46.38 / 40.57, oblique 45.22 / 40.61, parallel 42.85 / 39.34, diagonal 44.95 / 39.69,
// face 43.17 / 43.12, inside 50.40 / 50.40, fov150 59.25 / 40.36, off-axis 44.77 / 38.46.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "reference/image_metrics.h"
#include "shear_warp_test_support.h"
#include "volume/volume_loader.h"

namespace sw {
namespace {

TEST(RealDataViews, Ch2FromEveryKindOfView) {
  ASSERT_TRUE(std::filesystem::exists(SW_CH2_NII))
      << SW_CH2_NII << " is missing: apt-get install mricron-data (tools/install-deps.sh)";
  volume::LoadOptions load;
  load.progress = false;
  const volume::Volume volume = volume::loadVolume(SW_CH2_NII, load);
  const auto tf =
      volume::TransferFunction::parse("0:0:0:0:0,0.2:0:0:0:0,0.5:1:0.8:0.6:0.1,1:1:1:1:0.6");
  CameraSpec parallel = test::perspectiveCamera({-2.0, 0.5, 1.0});
  parallel.projection = Projection::kParallel;
  parallel.orthoHeight = 1.3;
  CameraSpec offAxis;
  offAxis.projection = Projection::kOffAxis;
  offAxis.eye = {0.2, 0.1, 1.5};
  offAxis.screenLL = {-0.6, -0.45, 0.6};
  offAxis.screenLR = {0.5, -0.45, 0.6};
  offAxis.screenUL = {-0.6, 0.4, 0.6};
  const struct {
    const char* name;
    CameraSpec camera;
    double minPsnr, minPsnrMasked;
  } cases[] = {
      {"front", test::perspectiveCamera({0, 0, 2.8}), 44.4, 38.5},
      {"oblique", test::perspectiveCamera({1.5, 1.0, 2.0}), 43.2, 38.6},
      {"parallel", parallel, 40.8, 37.3},
      {"diagonal", test::perspectiveCamera({1.7, 1.7, 1.7}), 42.9, 37.6},
      {"face", test::perspectiveCamera({0.05, 0.02, 0.43}, {0, 0, -1}, 100.0), 41.1, 41.1},
      {"inside", test::perspectiveCamera({0.1, 0.05, 0.1}, {0.6, 0.3, -0.6}, 120.0), 48.4, 48.4},
      {"fov150", test::perspectiveCamera({0.3, 0.2, 0.9}, {0, 0, 0}, 150.0), 57.2, 38.3},
      {"off-axis", offAxis, 42.7, 36.4},
  };
  for (const auto& c : cases) {
    const auto result = test::renderShearWarp(volume, tf, c.camera, 96, 96);
    const Image reference = test::renderReference(volume, tf, c.camera, 96, 96);
    const auto cmp = reference::compareImages(reference, result.image);
    std::printf("%-9s %zu part(s): PSNR %.2f dB, masked %.2f dB over %lld px, SSIM %.4f\n", c.name,
                result.plan.parts.size(), cmp.psnr, cmp.psnrMasked,
                static_cast<long long>(cmp.maskedPixels), cmp.ssim);
    EXPECT_GT(cmp.psnr, c.minPsnr) << c.name;
    EXPECT_GT(cmp.psnrMasked, c.minPsnrMasked) << c.name;
    // The mask holds the head, not a handful of pixels (the smallest, fov150's, measures 119
    // of 9216), so the masked PSNR measures something.
    EXPECT_GE(cmp.maskedPixels, 100) << c.name;
  }
}

}  // namespace
}  // namespace sw
