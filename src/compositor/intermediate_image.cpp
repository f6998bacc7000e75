#include "compositor/intermediate_image.h"

#include <algorithm>

#include "core/check.h"

namespace sw::compositor {

int channelsOf(PixelLayout layout) { return layout == PixelLayout::kLuminanceAlpha ? 2 : 4; }

const char* pixelLayoutName(PixelLayout layout) {
  switch (layout) {
    case PixelLayout::kRgba:
      return "rgba";
    case PixelLayout::kLuminanceAlpha:
      return "luminance-alpha";
  }
  return "unknown";
}

void IntermediateImage::resize(int width, int height, PixelLayout layout) {
  reshape(width, height, layout);
  std::fill(mSamples.begin(), mSamples.end(), 0.0f);
}

void IntermediateImage::reshape(int width, int height, PixelLayout layout) {
  SW_CHECK(width >= 0 && height >= 0);
  mWidth = width;
  mHeight = height;
  mLayout = layout;
  mChannels = channelsOf(layout);
  mSamples.resize(static_cast<size_t>(height) * rowFloats());
}

void IntermediateImage::clearRows(int first, int last) {
  SW_CHECK(first >= 0 && first <= last && last <= mHeight);
  std::fill(rowData(first), rowData(first) + static_cast<size_t>(last - first) * rowFloats(), 0.0f);
}

glm::vec4* IntermediateImage::row(int y) {
  SW_CHECK(mLayout == PixelLayout::kRgba);
  return reinterpret_cast<glm::vec4*>(rowData(y));
}

const glm::vec4* IntermediateImage::row(int y) const {
  SW_CHECK(mLayout == PixelLayout::kRgba);
  return reinterpret_cast<const glm::vec4*>(rowData(y));
}

glm::vec4 IntermediateImage::rgba(int x, int y) const {
  const float* p = rowData(y) + static_cast<size_t>(x) * mChannels;
  if (mLayout == PixelLayout::kRgba) return {p[0], p[1], p[2], p[3]};
  return {mTint * p[0], p[1]};
}

PixelWindow IntermediateImage::touchedWindow() const {
  PixelWindow w{mWidth, mHeight, 0, 0};
  for (int y = 0; y < mHeight; ++y) {
    for (int x = 0; x < mWidth; ++x) {
      if (alpha(x, y) > 0.0f) {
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
