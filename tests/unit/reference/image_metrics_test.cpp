// Image metrics against closed forms: a uniform colour offset delta has MSE delta^2, so PSNR
// is exactly -20 log10(delta); SSIM is 1 for identical images and falls for structural
// change; masking keeps only pixels with alpha > 0.01 in either image.

#include "reference/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace sw::reference {
namespace {

Image gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.at(x, y) = glm::vec4(static_cast<float>(x) / static_cast<float>(w),
                                 static_cast<float>(y) / static_cast<float>(h), 0.5f, 1.0f);
  return image;
}

TEST(ImageMetrics, IdenticalImagesAreInfinitePsnrAndUnitSsim) {
  const Image a = gradient(32, 24);
  const ImageComparison c = compareImages(a, a);
  EXPECT_EQ(c.rmse, 0.0);
  EXPECT_TRUE(std::isinf(c.psnr));
  EXPECT_DOUBLE_EQ(c.ssim, 1.0);
  EXPECT_EQ(c.pixelsDiffering8, 0);
}

TEST(ImageMetrics, UniformOffsetGivesTheClosedFormPsnr) {
  const Image a = gradient(40, 40);
  Image b = a;
  const float delta = 0.125f;  // exact in binary, so the expected MSE is exact too
  for (glm::vec4& p : b.pixels()) p += glm::vec4(delta, delta, delta, 0.0f);
  const ImageComparison c = compareImages(a, b);
  EXPECT_NEAR(c.rmse, 0.125, 1e-7);
  EXPECT_NEAR(c.psnr, -20.0 * std::log10(0.125), 1e-5);
  EXPECT_EQ(c.maskedPixels, 1600);
  EXPECT_NEAR(c.psnrMasked, c.psnr, 1e-9);
}

TEST(ImageMetrics, MaskIgnoresPixelsEmptyInBothImages) {
  Image a(20, 20), b(20, 20);
  // A 5x4 drawn region; the rest is transparent background in both images.
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      a.at(x, y) = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
      b.at(x, y) = glm::vec4(0.25f, 0.5f, 0.5f, 1.0f);
    }
  const ImageComparison c = compareImages(a, b);
  EXPECT_EQ(c.maskedPixels, 20);
  // Masked MSE: (0.25^2) / 3 over the drawn pixels; whole-image MSE is 20x smaller.
  EXPECT_NEAR(c.psnrMasked, 10.0 * std::log10(3.0 / 0.0625), 1e-5);
  EXPECT_NEAR(c.psnr, 10.0 * std::log10(3.0 * 400.0 / (20.0 * 0.0625)), 1e-5);
}

TEST(ImageMetrics, SsimFallsForNoiseButNotForTinyShifts) {
  const Image a = gradient(64, 64);
  Image noisy = a, nudged = a;
  for (size_t i = 0; i < noisy.pixels().size(); ++i) {
    const float n = static_cast<float>(i * 2654435761u % 1000u) / 1000.0f - 0.5f;  // pseudo-noise
    noisy.pixels()[i] += glm::vec4(0.3f * n, 0.3f * n, 0.3f * n, 0.0f);
    nudged.pixels()[i] += glm::vec4(0.001f, 0.001f, 0.001f, 0.0f);
  }
  EXPECT_LT(compareImages(a, noisy).ssim, 0.5);
  EXPECT_GT(compareImages(a, nudged).ssim, 0.999);
}

TEST(ImageMetrics, MismatchedOrTinyImagesAreErrors) {
  EXPECT_THROW(compareImages(gradient(20, 20), gradient(20, 21)), Error);
  EXPECT_THROW(compareImages(gradient(10, 20), gradient(10, 20)), Error);
}

}  // namespace
}  // namespace sw::reference
