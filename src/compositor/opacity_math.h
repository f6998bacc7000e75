#pragma once
// 1 - e^y for y <= 0, the opacity of a segment whose log-transparency is y
// (alpha = 1 - (1 - a)^x = 1 - e^(x ln(1 - a))). It runs once per composited sample, where
// libm's expm1f cost a quarter of the frame; this form is branch-light and its absolute
// error stays below 3e-7 (opacity_math_test measures it against std::expm1 in double), far
// under the 1/510 that could move an 8-bit channel even summed over thousands of samples.

#include <bit>
#include <cstdint>

namespace sw::compositor {

inline float opacityFromLogTransparency(float y) {
  if (y > -0.0625f) {
    // Series: 1 - e^y = -y (1 + y/2 + y^2/6 + y^3/24 + y^4/120 + y^5/720); the next term
    // is below 4e-10 here, and no cancellation occurs for small |y|.
    return -y * (1.0f +
                 y * (0.5f + y * (1.0f / 6.0f +
                                  y * (1.0f / 24.0f + y * (1.0f / 120.0f + y * (1.0f / 720.0f))))));
  }
  if (y < -87.0f) return 1.0f;  // e^y below float's normal range (also y = -inf)
  // e^y = 2^n 2^f with n = round(y log2 e), |f| <= 1/2; 2^f by its degree-7 Taylor series
  // (remainder (ln 2 / 2)^8 / 8! < 5e-9).
  const float t = y * 1.44269504088896f;
  const float n = static_cast<float>(static_cast<int32_t>(t - 0.5f));  // t < 0: truncation rounds
  const float f = t - n;
  const float p =
      1.0f +
      f * (0.693147181f +
           f * (0.240226507f +
                f * (0.0555041087f +
                     f * (0.00961812911f +
                          f * (0.00133335581f + f * (0.000154035304f + f * 0.0000152527338f))))));
  const float scale =
      std::bit_cast<float>(static_cast<uint32_t>(static_cast<int32_t>(n) + 127) << 23);
  return 1.0f - p * scale;
}

}  // namespace sw::compositor
