// TradeScore (tools/sw-bench/trade_score.h) on flat images, where every definition has a
// closed form: a constant offset c has MSE c^2 on every frame and no spurious change
// (popping 0); a flicker of c on every other frame against a reference brightening by d a
// frame changes the error by c per frame against the reference's d (popping c / d); popping
// is undefined for one frame or a reference that does not move.

#include "sw-bench/trade_score.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sw::bench {
namespace {

Image flat(float value) {
  Image image(16, 16);
  for (glm::vec4& p : image.pixels()) p = glm::vec4(value, value, value, 1.0f);
  return image;
}

TEST(TradeScore, AConstantOffsetIsErrorWithoutPopping) {
  TradeScore score;
  for (int f = 0; f < 4; ++f)
    score.add(flat(0.25f + 0.125f * static_cast<float>(f)),
              flat(0.375f + 0.125f * static_cast<float>(f)));
  const TradeError e = score.result();
  ASSERT_TRUE(e.psnr && e.psnrMasked && e.popping && e.ssim);
  EXPECT_NEAR(*e.psnr, -20.0 * std::log10(0.125), 1e-9);
  EXPECT_NEAR(*e.psnrMasked, *e.psnr, 1e-12);
  EXPECT_EQ(*e.popping, 0.0);
}

TEST(TradeScore, AFlickerPopsByItsSizeOverTheReferencesChange) {
  TradeScore score;
  for (int f = 0; f < 5; ++f)
    score.add(flat(0.25f + 0.125f * static_cast<float>(f)),
              flat(0.25f + 0.125f * static_cast<float>(f) + (f % 2 ? 0.0625f : 0.0f)));
  ASSERT_TRUE(score.result().popping);
  EXPECT_NEAR(*score.result().popping, 0.5, 1e-12);
}

TEST(TradeScore, PoppingNeedsTwoFramesAndAMovingReference) {
  TradeScore one;
  one.add(flat(0.5f), flat(0.25f));
  EXPECT_FALSE(one.result().popping);
  TradeScore still;
  still.add(flat(0.5f), flat(0.25f));
  still.add(flat(0.5f), flat(0.375f));
  EXPECT_FALSE(still.result().popping);
  TradeScore exact;
  exact.add(flat(0.5f), flat(0.5f));
  EXPECT_FALSE(exact.result().psnr);  // identical images: PSNR infinite, reported as null
}

}  // namespace
}  // namespace sw::bench
