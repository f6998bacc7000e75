// A volume 1e6 m from the world origin, the eye moved with it (docs/shear-warp.md, "The
// extremes"): a CAVE's room frame or a geo-referenced scene. The matrices are composed
// camera-relative (camera_matrices.h), so the picture must be the one at the origin. Oracles:
// shear-warp's own image of the same scene at the origin (only the offset differs), and the
// reference ray caster's image at the origin. The reference has no volume offset (the
// contract centres every volume at the origin, and its rays are built in that frame), so it
// judges the translated images through the scene they must equal.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "extremes_support.h"
#include "test_support.h"

namespace sw {
namespace {

CameraSpec translated(CameraSpec camera, const glm::dvec3& offset) {
  camera.eye += offset;
  camera.center += offset;
  return camera;
}

// Measured: the largest channel difference from the image at the origin is at most 5.96e-8
// (one float rounding of a channel) over every offset and view, most of them 0 (the offset
// cancels in relativeFromIndex before anything is multiplied); 1e-6 allows for a compiler's
// different rounding. Against the reference at the origin the PSNR is the origin's:
// perspective 27.60, at a face 40.13, inside 43.71, parallel 38.44 dB (bounds 1.5 to 2 dB
// below, as in shear_warp_accuracy_test.cpp). The direction is generic on purpose: along
// (0.35, 0.25, 1) a parallel ray leaves through a side face exactly at a slice, and the
// offset's rounding (1e-16 of the direction) moved such boundary samples in or out,
// measured as a difference of 0.17; that is the side faces' one-slice band, not the offset.
TEST(FarFromTheOrigin, AVolumeAMillionMetresAwayLooksAsAtTheOrigin) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const double face = test::faceHalfDepth(volume);
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = 2.8 * glm::normalize(glm::dvec3(0.3141, 0.2718, 1.0));
  parallel.orthoHeight = 1.5;
  const struct {
    const char* name;
    CameraSpec camera;
    double minPsnr;
  } views[] = {{"perspective", test::perspectiveCamera(parallel.eye), 26.0},
               {"at a face", test::perspectiveCamera({0.1, 0.05, face + 0.02}, {}, 90.0), 38.5},
               {"inside", test::perspectiveCamera({0.1, 0.05, 0.2}, {}, 90.0), 42.0},
               {"parallel", parallel, 36.5}};
  for (const glm::dvec3& offset :
       {glm::dvec3(1e6, 0.0, 0.0), glm::dvec3(0.0, 0.0, -1e6), glm::dvec3(1e6, -2e6, 5e5)}) {
    for (const auto& view : views) {
      const std::string what = std::string(view.name) + " offset " + std::to_string(offset.x) +
                               "," + std::to_string(offset.y) + "," + std::to_string(offset.z);
      const Image atOrigin = test::renderShearWarp(volume, tf, view.camera, 64, 64).image;
      test::ShearWarpSettings settings;
      settings.volumeCenter = offset;
      const Image far =
          test::renderShearWarp(volume, tf, translated(view.camera, offset), 64, 64, settings)
              .image;
      const double difference = test::maxChannelDifference(far, atOrigin);
      std::printf("%s: largest channel difference from the origin %.3g\n", what.c_str(),
                  difference);
      EXPECT_EQ(test::nonFinitePixels(far), 0) << what;
      EXPECT_LE(difference, 1e-6) << what;
      const reference::ImageComparison c =
          reference::compareImages(far, test::renderReference(volume, tf, view.camera, 64, 64));
      std::printf("%s: PSNR against the reference at the origin %.2f dB\n", what.c_str(), c.psnr);
      EXPECT_GE(c.psnr, view.minPsnr) << what;
    }
  }
}

}  // namespace
}  // namespace sw
