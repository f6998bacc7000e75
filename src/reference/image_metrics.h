#pragma once
// Image comparison metrics on linear RGB in [0, 1] (docs/shear-warp.md):
// - RMSE and PSNR = 10 log10(1 / MSE) over the three colour channels of every pixel;
// - the same masked to pixels whose alpha exceeds 0.01 in either image (what a renderer drew,
//   so large empty backgrounds cannot inflate the score);
// - SSIM (Wang et al. 2004) on luminance Y = 0.2126 R + 0.7152 G + 0.0722 B with an 11x11
//   Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03, L = 1, averaged over the window
//   positions that fit inside the image (no padding).
// Identical images have MSE 0 and PSNR +infinity.

#include <cstdint>

#include "core/image.h"

namespace sw::reference {

inline constexpr float kMaskAlpha = 0.01f;

struct ImageComparison {
  double rmse = 0.0;
  double psnr = 0.0;
  double rmseMasked = 0.0;
  double psnrMasked = 0.0;
  int64_t maskedPixels = 0;
  double ssim = 1.0;
  int maxChannelDifference8 = 0;  // largest difference of an 8-bit RGBA channel
  int64_t pixelsDiffering8 = 0;   // pixels with any 8-bit RGBA channel different
};

// Throws sw::Error if the sizes differ or an image is smaller than the 11x11 SSIM window.
ImageComparison compareImages(const Image& a, const Image& b);

double psnrFromMse(double mse);

}  // namespace sw::reference
