// Image metrics against closed forms: a uniform colour offset delta has MSE delta^2, so PSNR
// is exactly -20 log10(delta); SSIM is 1 for identical images and falls for structural
// change; masking keeps only pixels with alpha > 0.01 in either image.

#include "reference/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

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

Image filled(int w, int h, float value) {
  Image image(w, h);
  for (glm::vec4& p : image.pixels()) p = glm::vec4(value, value, value, 1.0f);
  return image;
}

// SSIM's constants (Wang et al. 2004, as the header gives them): C1 = (0.01 L)^2, C2 =
// (0.03 L)^2 with L = 1; grey pixels have luminance Y = value (the weights sum to 1).
constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;

TEST(ImageMetrics, SsimOfTwoFlatImagesIsTheLuminanceTermAlone) {
  // Every window has zero variance and covariance, so the structure term is C2 / C2 = 1 and
  // SSIM = (2 a b + C1) / (a^2 + b^2 + C1) exactly.
  for (const auto& [a, b] : {std::pair{0.5, 0.25}, std::pair{0.1, 0.9}, std::pair{0.0, 0.02}}) {
    const double expected = (2 * a * b + kC1) / (a * a + b * b + kC1);
    EXPECT_NEAR(
        compareImages(filled(30, 20, static_cast<float>(a)), filled(30, 20, static_cast<float>(b)))
            .ssim,
        expected, 1e-7)
        << a << " " << b;
  }
}

TEST(ImageMetrics, SsimOfACheckerboardAndItsNegativeHasTheClosedForm) {
  // a = 0.5 + d s, b = 0.5 - d s with s = +-1 alternating like a checkerboard. With the 11
  // Gaussian weights g_t (sigma 1.5, normalised) split into E = sum over even offsets t and
  // O = over odd ones, a window sees s's mean +-(E - O)^2 =: +-m and s^2 = 1, so
  //   mean a = 0.5 + d m', mean b = 0.5 - d m' (m' = +-m), var a = var b = d^2 (1 - m^2),
  //   cov = -d^2 (1 - m^2),
  // and SSIM = (2 (0.25 - d^2 m^2) + C1) / (2 (0.25 + d^2 m^2) + C1)
  //          * (-2 v + C2) / (2 v + C2),  v = d^2 (1 - m^2), the same for every window.
  double even = 0.0, odd = 0.0;
  for (int t = -5; t <= 5; ++t) (t % 2 == 0 ? even : odd) += std::exp(-t * t / (2.0 * 1.5 * 1.5));
  const double m = (even - odd) * (even - odd) / ((even + odd) * (even + odd));
  const double d = 0.25, v = d * d * (1.0 - m * m);
  const double expected = (2 * (0.25 - d * d * m * m) + kC1) / (2 * (0.25 + d * d * m * m) + kC1) *
                          (-2 * v + kC2) / (2 * v + kC2);
  Image a(24, 24), b(24, 24);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const float s = (x + y) % 2 == 0 ? 1.0f : -1.0f;
      const float va = 0.5f + 0.25f * s, vb = 0.5f - 0.25f * s;
      a.at(x, y) = glm::vec4(va, va, va, 1.0f);
      b.at(x, y) = glm::vec4(vb, vb, vb, 1.0f);
    }
  EXPECT_NEAR(compareImages(a, b).ssim, expected, 1e-9);
  EXPECT_LT(expected, -0.9);  // anti-correlated structure: SSIM near -1, not merely low
}

TEST(ImageMetrics, MismatchedOrTinyImagesAreErrors) {
  EXPECT_THROW(compareImages(gradient(20, 20), gradient(20, 21)), Error);
  EXPECT_THROW(compareImages(gradient(10, 20), gradient(10, 20)), Error);
}

}  // namespace
}  // namespace sw::reference
