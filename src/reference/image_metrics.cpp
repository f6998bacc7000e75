#include "reference/image_metrics.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace sw::reference {

namespace {

constexpr int kWindow = 11;
constexpr double kSigma = 1.5;

double luminance(const glm::vec4& p) {
  return 0.2126 * static_cast<double>(p.r) + 0.7152 * static_cast<double>(p.g) +
         0.0722 * static_cast<double>(p.b);
}

double ssimLuminance(const Image& a, const Image& b) {
  const int w = a.width(), h = a.height();
  std::vector<double> ya(static_cast<size_t>(w) * h), yb(ya.size());
  for (size_t i = 0; i < ya.size(); ++i) {
    ya[i] = luminance(a.pixels()[i]);
    yb[i] = luminance(b.pixels()[i]);
  }
  double kernel[kWindow];
  double sum = 0.0;
  for (int i = 0; i < kWindow; ++i) {
    const double x = i - kWindow / 2;
    kernel[i] = std::exp(-x * x / (2.0 * kSigma * kSigma));
    sum += kernel[i];
  }
  for (double& k : kernel) k /= sum;
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double total = 0.0;
  int64_t count = 0;
  for (int y0 = 0; y0 + kWindow <= h; ++y0) {
    for (int x0 = 0; x0 + kWindow <= w; ++x0) {
      double ma = 0, mb = 0, saa = 0, sbb = 0, sab = 0;
      for (int dy = 0; dy < kWindow; ++dy) {
        for (int dx = 0; dx < kWindow; ++dx) {
          const double weight = kernel[dy] * kernel[dx];
          const size_t i = static_cast<size_t>(y0 + dy) * w + (x0 + dx);
          ma += weight * ya[i];
          mb += weight * yb[i];
          saa += weight * ya[i] * ya[i];
          sbb += weight * yb[i] * yb[i];
          sab += weight * ya[i] * yb[i];
        }
      }
      const double va = saa - ma * ma, vb = sbb - mb * mb, cov = sab - ma * mb;
      total += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++count;
    }
  }
  return total / static_cast<double>(count);
}

}  // namespace

double psnrFromMse(double mse) {
  return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
}

ImageComparison compareImages(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    fail("compare", "image sizes differ: " + std::to_string(a.width()) + "x" +
                        std::to_string(a.height()) + " vs " + std::to_string(b.width()) + "x" +
                        std::to_string(b.height()));
  if (a.width() < kWindow || a.height() < kWindow)
    fail("compare", "images must be at least 11x11 pixels (the SSIM window)");
  ImageComparison result;
  double sum = 0.0, sumMasked = 0.0;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const glm::vec4& pa = a.pixels()[i];
    const glm::vec4& pb = b.pixels()[i];
    double squared = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(pa[c]) - static_cast<double>(pb[c]);
      squared += d * d;
    }
    sum += squared;
    if (pa.a > kMaskAlpha || pb.a > kMaskAlpha) {
      sumMasked += squared;
      ++result.maskedPixels;
    }
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int{quantize8(static_cast<double>(pa[c]))} -
                             int{quantize8(static_cast<double>(pb[c]))});
      result.maxChannelDifference8 = std::max(result.maxChannelDifference8, d);
      differs = differs || d != 0;
    }
    result.pixelsDiffering8 += differs;
  }
  const double mse = sum / (3.0 * static_cast<double>(a.pixels().size()));
  result.rmse = std::sqrt(mse);
  result.psnr = psnrFromMse(mse);
  const double mseMasked =
      result.maskedPixels ? sumMasked / (3.0 * static_cast<double>(result.maskedPixels)) : 0.0;
  result.rmseMasked = std::sqrt(mseMasked);
  result.psnrMasked = psnrFromMse(mseMasked);
  result.ssim = ssimLuminance(a, b);
  return result;
}

}  // namespace sw::reference
