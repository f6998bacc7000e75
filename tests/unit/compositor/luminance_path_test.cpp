// The luminance path (docs/performance.md): a transfer function of one hue is composited as
// luminance and opacity, two floats per intermediate pixel, instead of RGBA. Its oracle is the
// RGBA path on the same view (options.luminance = false).
//   - Grey (tint white): l accumulates exactly what r does, with the same weights in the same
//     order, and the warp's tint product is exact, so the intermediate pixels (expanded with
//     rgba()) and the screen are bit-identical to RGBA, scalar loop and SIMD kernel alike.
//   - Another hue: each entry's colour is within kHueTolerance of s * tint, and the two paths
//     round their sums differently (each of the <= n slice terms of a sum rounds by at most
//     2^-24 of a value <= 1), so a channel differs by at most
//     kHueTolerance + 2 n 2^-24, in the intermediate image and on the screen (the bilinear
//     filter and compositing are convex combinations, plus three float roundings).
// The detection of one hue (TfTable) is pinned by hand-made tables.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "compositor/classified_volume.h"
#include "compositor/span_kernel.h"
#include "shear_warp_test_support.h"
#include "test_support.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

struct View {
  std::string name;
  CameraSpec camera;
  double quality = 1.0;
};

std::vector<View> views() {
  std::vector<View> out;
  const CameraSpec c = test::perspectiveCamera({0.4, 0.3, 2.6});
  out.push_back({"perspective", c});
  out.push_back({"perspective q = 0.4 (kernel gathers)", c, 0.4});
  CameraSpec ortho = c;
  ortho.projection = Projection::kParallel;
  ortho.orthoHeight = 1.3;
  out.push_back({"parallel", ortho});
  out.push_back({"eye inside, split into pyramids",
                 test::perspectiveCamera({0.05, 0.02, 0.3}, glm::dvec3(0.0), 100.0)});
  return out;
}

double maxChannelDifference(const IntermediateImage& a, const IntermediateImage& b) {
  double worst = 0.0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(static_cast<double>(a.rgba(x, y)[c]) -
                                         static_cast<double>(b.rgba(x, y)[c])));
  return worst;
}

bool sameRgbaBits(const IntermediateImage& a, const IntermediateImage& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const glm::vec4 p = a.rgba(x, y), q = b.rgba(x, y);
      if (std::memcmp(&p, &q, sizeof p) != 0) return false;
    }
  return true;
}

struct Pair {
  test::ShearWarpResult luminance, rgba;
};

Pair renderBoth(const volume::Volume& volume, const volume::TransferFunction& tf, const View& view,
                bool simd) {
  test::ShearWarpSettings on, off;
  on.quality = off.quality = view.quality;
  on.options.simd = off.options.simd = simd;
  off.options.luminance = false;
  on.background = off.background = {0.2, 0.3, 0.4};
  return {test::renderShearWarp(volume, tf, view.camera, 96, 96, on),
          test::renderShearWarp(volume, tf, view.camera, 96, 96, off)};
}

// Whether the pair is a real comparison: both layouts as intended, a visible picture.
void expectMeaningful(const Pair& p, const std::string& what) {
  ASSERT_EQ(p.luminance.intermediates.size(), p.rgba.intermediates.size()) << what;
  for (size_t i = 0; i < p.rgba.intermediates.size(); ++i) {
    EXPECT_EQ(p.luminance.intermediates[i].layout(), PixelLayout::kLuminanceAlpha) << what;
    EXPECT_EQ(p.luminance.intermediates[i].channels(), 2) << what;
    EXPECT_EQ(p.rgba.intermediates[i].layout(), PixelLayout::kRgba) << what;
  }
  EXPECT_GT(p.rgba.stats.samples, 1000) << what;
  EXPECT_EQ(p.luminance.stats.samples, p.rgba.stats.samples) << what;
}

TEST(LuminancePath, GreyIsBitIdenticalToRgba) {
  const volume::Volume volume = volume::makeSynthetic("engine:128x128x55", {});
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  for (const bool simd : {false, true}) {
    if (simd && !spanKernelAvailable()) continue;
    for (const View& view : views()) {
      const std::string what = view.name + (simd ? ", SIMD" : ", scalar");
      const Pair p = renderBoth(volume, tf, view, simd);
      expectMeaningful(p, what);
      for (size_t i = 0; i < p.rgba.intermediates.size(); ++i) {
        EXPECT_EQ(p.luminance.intermediates[i].tint(), glm::vec3(1.0f)) << what;
        EXPECT_TRUE(sameRgbaBits(p.luminance.intermediates[i], p.rgba.intermediates[i])) << what;
      }
      EXPECT_EQ(std::memcmp(p.luminance.image.pixels().data(), p.rgba.image.pixels().data(),
                            p.rgba.image.pixels().size() * sizeof(glm::vec4)),
                0)
          << what;
      if (simd) {
        EXPECT_GT(p.luminance.stats.spanSamples, p.luminance.stats.samples / 2) << what;
      }
    }
  }
}

TEST(LuminancePath, OneHueMatchesRgbaWithinTheBound) {
  const volume::Volume volume = volume::makeSynthetic("engine:128x128x55", {});
  // Black to orange; one constant colour; a green-led hue (hue channel 1).
  const char* hues[] = {"0:0:0:0:0,1:1:0.5:0:1",
                        "0:0.9:0.6:0.3:0,0.4:0.9:0.6:0.3:0.2,1:0.9:0.6:0.3:0.9",
                        "0:0:0:0:0,0.3:0.06:0.3:0.12:0.1,1:0.2:1:0.4:0.8"};
  for (const char* spec : hues) {
    const volume::TransferFunction tf = volume::TransferFunction::parse(spec);
    for (const View& view : views()) {
      const std::string what = view.name + ", TF " + spec;
      const Pair p = renderBoth(volume, tf, view, true);
      expectMeaningful(p, what);
      double worstIntermediate = 0.0;
      int64_t slices = 0;
      for (size_t i = 0; i < p.rgba.intermediates.size(); ++i) {
        worstIntermediate =
            std::max(worstIntermediate,
                     maxChannelDifference(p.luminance.intermediates[i], p.rgba.intermediates[i]));
        slices = std::max(slices, p.rgba.plan.parts[i].nk);
      }
      const double bound = static_cast<double>(kHueTolerance) +
                           2.0 * static_cast<double>(slices) * std::ldexp(1.0, -24);
      EXPECT_LE(worstIntermediate, bound) << what;
      EXPECT_LE(test::maxChannelDifference(p.luminance.image, p.rgba.image),
                bound + 3.0 * std::ldexp(1.0, -24))
          << what;
      std::printf("%-40s %-50s intermediate %.2e screen %.2e (bound %.2e)\n", view.name.c_str(),
                  spec, worstIntermediate,
                  test::maxChannelDifference(p.luminance.image, p.rgba.image), bound);
    }
  }
}

TEST(LuminancePath, OneHueIsDetectedFromTheTable) {
  const auto table = [](const char* spec) {
    return TfTable(volume::TransferFunction::parse(spec), 4081);
  };
  const TfTable grey = table("ramp");
  EXPECT_TRUE(grey.grey);
  EXPECT_TRUE(grey.oneHue);
  EXPECT_EQ(grey.tint, glm::vec3(1.0f));
  EXPECT_EQ(grey.hueChannel, 0);

  const TfTable orange = table("0:0:0:0:0,1:1:0.5:0:1");
  EXPECT_FALSE(orange.grey);
  EXPECT_TRUE(orange.oneHue);
  EXPECT_EQ(orange.tint, glm::vec3(1.0f, 0.5f, 0.0f));
  EXPECT_EQ(orange.hueChannel, 0);

  const TfTable green = table("0:0:0:0:0,1:0.2:1:0.4:0.8");
  EXPECT_TRUE(green.oneHue);
  EXPECT_EQ(green.hueChannel, 1);
  EXPECT_EQ(green.tint[1], 1.0f);
  EXPECT_NEAR(green.tint[0], 0.2f, 1e-7);
  EXPECT_NEAR(green.tint[2], 0.4f, 1e-7);

  // All black is grey; two hues, or one hue off by more than the tolerance, are not one hue.
  EXPECT_TRUE(table("0:0:0:0:0,1:0:0:0:1").oneHue);
  const TfTable two = table("0:0:0:1:0,1:1:0:0:1");
  EXPECT_FALSE(two.oneHue);
  EXPECT_EQ(two.tint, glm::vec3(1.0f));
  EXPECT_FALSE(table("0:0.5:0.25:0:0,1:1:0.50001:0:1").oneHue);
}

TEST(LuminancePath, ColouredTransferFunctionsStayRgba) {
  const volume::Volume volume = volume::makeSynthetic("sphere", {});
  const volume::TransferFunction tf =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:1:0.2:0:0.05,0.7:0.1:0.8:1:0.4,1:1:1:1:0.9");
  const test::ShearWarpResult r = test::renderShearWarp(volume, tf, views()[0].camera, 48, 48);
  ASSERT_FALSE(r.intermediates.empty());
  EXPECT_EQ(r.intermediates[0].layout(), PixelLayout::kRgba);
}

}  // namespace
}  // namespace sw::compositor
