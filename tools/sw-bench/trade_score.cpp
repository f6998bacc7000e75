// TradeScore: see trade_score.h.

#include "sw-bench/trade_score.h"

#include <cmath>

#include "core/check.h"
#include "reference/image_metrics.h"

namespace sw::bench {
namespace {

std::optional<double> finiteOrNull(double value) {
  return std::isfinite(value) ? std::optional<double>(value) : std::nullopt;
}

}  // namespace

void TradeScore::add(const Image& reference, const Image& image) {
  const reference::ImageComparison c = reference::compareImages(reference, image);
  const double pixels = static_cast<double>(image.pixels().size());
  mSquared += c.rmse * c.rmse * 3.0 * pixels;
  mSquaredMasked += c.rmseMasked * c.rmseMasked * 3.0 * static_cast<double>(c.maskedPixels);
  mValues += 3 * static_cast<int64_t>(image.pixels().size());
  mValuesMasked += 3 * c.maskedPixels;
  mSsim += c.ssim;
  if (mFrames > 0) {
    SW_CHECK_EQ(mPreviousReference.pixels().size(), reference.pixels().size());
    for (size_t i = 0; i < image.pixels().size(); ++i)
      for (int ch = 0; ch < 3; ++ch) {
        const double d = static_cast<double>(reference.pixels()[i][ch]) -
                         static_cast<double>(mPreviousReference.pixels()[i][ch]);
        const double e = static_cast<double>(image.pixels()[i][ch]) -
                         static_cast<double>(mPreviousImage.pixels()[i][ch]) - d;
        mChange += d * d;
        mSpuriousChange += e * e;
      }
  }
  mPreviousReference = reference;
  mPreviousImage = image;
  ++mFrames;
}

TradeError TradeScore::result() const {
  TradeError r;
  if (mFrames == 0) return r;
  r.psnr = finiteOrNull(reference::psnrFromMse(mSquared / static_cast<double>(mValues)));
  if (mValuesMasked > 0)
    r.psnrMasked =
        finiteOrNull(reference::psnrFromMse(mSquaredMasked / static_cast<double>(mValuesMasked)));
  r.ssim = mSsim / mFrames;
  if (mFrames > 1 && mChange > 0.0) r.popping = std::sqrt(mSpuriousChange / mChange);
  return r;
}

}  // namespace sw::bench
