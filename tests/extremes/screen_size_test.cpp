// Tiny and huge screens (docs/shear-warp.md, "The extremes"). The intermediate image depends
// on the eye alone, the screen only on the warp, so a tiny screen's pixels are exactly pixels
// of a larger screen with the same aspect whose centres fall on the same rays: 1x1 is the
// centre of 63x63, and 2x3 is pixels (1 | 4, 1 | 4 | 7) of 6x9 (NDC -0.5, 0.5 across and 2/3,
// 0, -2/3 down in both). That is the oracle for tiny screens, with the reference beside it;
// a 16384-pixel row or column is held to the reference. A screen never makes the intermediate
// image large, so its limit of 32768 pixels per side is reached through the quality.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/trigonometric.hpp>
#include <string>
#include <vector>

#include "compositor/screen_warp.h"
#include "extremes_support.h"
#include "test_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

struct Tiny {
  int width, height;  // the tiny screen
  int largeWidth, largeHeight;
  std::vector<int> columns;  // of the large screen, one per tiny column
  std::vector<int> rows;
};

Image pick(const Image& large, const Tiny& t) {
  Image out(t.width, t.height);
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x)
      out.at(x, y) = large.at(t.columns[static_cast<size_t>(x)], t.rows[static_cast<size_t>(y)]);
  return out;
}

std::vector<CameraSpec> views(const volume::Volume& v) {
  const double face = test::faceHalfDepth(v);
  return {test::perspectiveCamera({0.9, 0.8, 2.5}),
          test::perspectiveCamera({0.1, 0.05, face + 0.02}, {}, 90.0),
          test::perspectiveCamera({0.1, 0.05, 0.2}, {0.0, 0.0, -1.0}, 90.0)};
}

// Measured: the reference's tiny pixels equal the large screen's bit for bit; shear-warp's
// differ by at most 5.96e-8 (one float rounding: the warp anchors are the same doubles), far
// within the float warp's bound (warpChannelErrorBound, 6.2e-5 on black). Shear-warp and the
// reference are 0.0048 to 0.0092 apart (largest channel), and 0.066 for 2x3 seen from afar,
// where a pixel centre lands on the volume's edge; bounded by 0.1.
TEST(ScreenSize, TinyScreensAreThePixelsOfALargerOne) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const Tiny tinies[] = {{1, 1, 63, 63, {31}, {31}}, {2, 3, 6, 9, {1, 4}, {1, 4, 7}}};
  for (const Tiny& t : tinies) {
    for (const CameraSpec& camera : views(volume)) {
      const std::string what = std::to_string(t.width) + "x" + std::to_string(t.height) + " from " +
                               std::to_string(camera.eye.z);
      const Image sw = test::renderShearWarp(volume, tf, camera, t.width, t.height).image;
      const Image ref = test::renderReference(volume, tf, camera, t.width, t.height);
      const Image swLarge =
          pick(test::renderShearWarp(volume, tf, camera, t.largeWidth, t.largeHeight).image, t);
      const Image refLarge =
          pick(test::renderReference(volume, tf, camera, t.largeWidth, t.largeHeight), t);
      const double swShift = test::maxChannelDifference(sw, swLarge);
      const double refShift = test::maxChannelDifference(ref, refLarge);
      const double apart = test::maxChannelDifference(sw, ref);
      std::printf("%s: shear-warp %.3g and reference %.3g from the large screen, %.3g apart\n",
                  what.c_str(), swShift, refShift, apart);
      EXPECT_EQ(test::nonFinitePixels(sw), 0) << what;
      EXPECT_EQ(test::nonFinitePixels(ref), 0) << what;
      EXPECT_LE(swShift, compositor::warpChannelErrorBound(1.0, 0.0)) << what;
      EXPECT_EQ(refShift, 0.0) << what;
      EXPECT_LE(apart, 0.1) << what;
    }
  }
}

// A 16384-pixel row and column (sw-render's largest --size side) at horizontal (vertical)
// half-angles of 20 and 85 degrees: the field of view along the short side is then 0.0025
// degrees or less. Measured PSNR against the reference: far 38.29 (row) and 39.01 dB
// (column), at a face 44.83 and 44.14 dB; bounds 1.5 to 2 dB below.
TEST(ScreenSize, A16384PixelRowAndColumnMatchTheReference) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const double face = test::faceHalfDepth(volume);
  const struct {
    const char* name;
    glm::dvec3 eye;
    double halfAngleDeg;  // along the long side
    double minPsnr;
  } cases[] = {{"far", {0.3, 0.05, 2.5}, 20.0, 36.5},
               {"at a face", {0.1, 0.05, face + 0.02}, 85.0, 42.5}};
  for (const auto& c : cases) {
    for (const bool row : {true, false}) {
      const int width = row ? 16384 : 1, height = row ? 1 : 16384;
      CameraSpec camera = test::perspectiveCamera(c.eye);
      const double tanLong = std::tan(glm::radians(c.halfAngleDeg));
      // tan(fovy / 2) is the vertical half-extent; across, it is scaled by the aspect W / H.
      camera.fovyDeg = glm::degrees(2.0 * std::atan(row ? tanLong / width : tanLong));
      const std::string what = std::string(c.name) + (row ? ", 16384x1" : ", 1x16384");
      const Image sw = test::renderShearWarp(volume, tf, camera, width, height).image;
      const Image ref = test::renderReference(volume, tf, camera, width, height);
      const double psnr = reference::psnrFromMse(std::pow(test::rmseRgb(sw, ref), 2.0));
      std::printf("%s: PSNR %.2f dB\n", what.c_str(), psnr);
      EXPECT_EQ(test::nonFinitePixels(sw), 0) << what;
      EXPECT_EQ(test::nonFinitePixels(ref), 0) << what;
      EXPECT_GE(psnr, c.minPsnr) << what;
    }
  }
}

// This case found that shear-warp named an empty viewport "the view matrix has non-finite
// entries" (the aspect ratio 0 / 16 spoiled the matrix first); cameraMatrices now checks the
// viewport before it divides.
TEST(ScreenSize, LimitsAreClearErrors) {
  const volume::Volume volume = volume::makeSynthetic("sphere:16x16x16", {});
  const volume::TransferFunction tf = volume::TransferFunction::ramp();
  const CameraSpec camera = test::perspectiveCamera({0.3, 0.2, 2.0});
  // 16 voxels at q = 3000 need 48000 intermediate pixels on a side, whatever the screen.
  test::ShearWarpSettings fine;
  fine.quality = 3000.0;
  EXPECT_EQ(test::errorInChild([&] { test::renderShearWarp(volume, tf, camera, 2, 2, fine); }),
            "view: the intermediate image would exceed 32768 pixels per side; lower --quality");
  EXPECT_EQ(test::errorInChild([&] { test::renderShearWarp(volume, tf, camera, 0, 16); }),
            "view: the viewport 0x16 is empty");
  for (const auto& [width, height] : {std::pair{0, 16}, std::pair{65537, 1}, std::pair{1, 65537}})
    EXPECT_EQ(test::errorInChild([&] { test::renderReference(volume, tf, camera, width, height); }),
              "--size: the image size must lie in [1, 65536] per side")
        << width << "x" << height;
}

}  // namespace
}  // namespace sw
