#pragma once
// A float RGBA image, row 0 at the top (docs/rendering-contract.md), pixels interleaved, linear
// values. rgb is the final pixel C + T * background; a is the accumulated opacity 1 - T. Images
// written as 8-bit quantise each channel to round(255 * clamp(x, 0, 1)).

#include <cstdint>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace sw {

class Image {
 public:
  Image() = default;
  Image(int width, int height);

  int width() const { return mWidth; }
  int height() const { return mHeight; }
  bool empty() const { return mPixels.empty(); }

  glm::vec4& at(int x, int y) { return mPixels[index(x, y)]; }
  const glm::vec4& at(int x, int y) const { return mPixels[index(x, y)]; }
  const std::vector<glm::vec4>& pixels() const { return mPixels; }
  std::vector<glm::vec4>& pixels() { return mPixels; }

 private:
  size_t index(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(mWidth) + static_cast<size_t>(x);
  }
  int mWidth = 0;
  int mHeight = 0;
  std::vector<glm::vec4> mPixels;
};

// round(255 * clamp(x, 0, 1)) as the contract defines an 8-bit channel. NaN maps to 0.
uint8_t quantize8(double x);

}  // namespace sw
