#pragma once
// TradeScore: one setting's error against the reference ray caster over a short rotation
// (docs/speed-vs-accuracy.md, "what is measured"), frame by frame in rotation order:
// - psnr, psnr_masked: PSNR of the mean squared error pooled over every frame's pixels
//   (masked: the pixels where either image has alpha above 0.01, reference/image_metrics.h);
// - ssim: the mean of the frames' SSIM;
// - popping: how much the image changes from frame to frame beyond what the reference does,
//   relative to what the reference does. With E_f = I_f - R_f (renderer minus reference,
//   RGB, every pixel) and D_f = R_{f+1} - R_f,
//     popping = sqrt(sum_f |E_{f+1} - E_f|^2 / sum_f |D_f|^2),
//   0 when the renderer's images move exactly as the reference's, 1 when their spurious
//   change is as large as the real one. Undefined (nullopt) with fewer than two frames or a
//   reference that does not change.

#include <cstdint>
#include <optional>

#include "core/image.h"

namespace sw::bench {

struct TradeError {
  std::optional<double> psnr, psnrMasked, ssim, popping;  // nullopt: undefined or infinite
};

class TradeScore {
 public:
  // Frame f's reference and image, f = 0, 1, ... in order; sizes must match.
  void add(const Image& reference, const Image& image);
  TradeError result() const;

 private:
  double mSquared = 0.0, mSquaredMasked = 0.0, mSsim = 0.0;
  int64_t mValues = 0, mValuesMasked = 0;
  int mFrames = 0;
  double mChange = 0.0, mSpuriousChange = 0.0;
  Image mPreviousReference, mPreviousImage;
};

}  // namespace sw::bench
