#include "core/image.h"

#include <cmath>

#include "core/check.h"

namespace sw {

Image::Image(int width, int height) : mWidth(width), mHeight(height) {
  SW_CHECK_GE(width, 0);
  SW_CHECK_GE(height, 0);
  mPixels.assign(static_cast<size_t>(width) * static_cast<size_t>(height), glm::vec4(0.0f));
}

uint8_t quantize8(double x) {
  if (!(x > 0.0)) return 0;  // also NaN
  if (x >= 1.0) return 255;
  return static_cast<uint8_t>(std::lround(255.0 * x));
}

}  // namespace sw
