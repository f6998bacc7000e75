#include "compositor/intermediate_image.h"

#include <algorithm>

#include "core/check.h"

namespace sw::compositor {

void IntermediateImage::resize(int width, int height) {
  SW_CHECK(width >= 0 && height >= 0);
  mWidth = width;
  mHeight = height;
  mPixels.assign(static_cast<size_t>(width) * static_cast<size_t>(height), glm::vec4(0.0f));
}

void IntermediateImage::reshape(int width, int height) {
  SW_CHECK(width >= 0 && height >= 0);
  mWidth = width;
  mHeight = height;
  mPixels.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
}

void IntermediateImage::clearRows(int first, int last) {
  SW_CHECK(first >= 0 && first <= last && last <= mHeight);
  std::fill(row(first), row(first) + static_cast<size_t>(last - first) * mWidth, glm::vec4(0.0f));
}

PixelWindow IntermediateImage::touchedWindow() const {
  PixelWindow w{mWidth, mHeight, 0, 0};
  for (int y = 0; y < mHeight; ++y) {
    const glm::vec4* r = row(y);
    for (int x = 0; x < mWidth; ++x) {
      if (r[x].a > 0.0f) {
        w.x0 = std::min(w.x0, x);
        w.x1 = std::max(w.x1, x + 1);
        w.y0 = std::min(w.y0, y);
        w.y1 = std::max(w.y1, y + 1);
      }
    }
  }
  if (w.empty()) return {};
  return w;
}

int IntermediateImage::textureSize(int extent) {
  int size = 1;
  while (size < extent) size *= 2;
  return size;
}

}  // namespace sw::compositor
