#pragma once
// The sheared intermediate image: float RGBA with associated (premultiplied) colour, as the
// compositing equations of CONTRACT.md accumulate it (rgb = C, a = 1 - T). Float, not 8-bit:
// faint transfer functions would lose most of their signal in 8 bits (SHEARWARP-NOTES.md).
// Pixel (x, y) covers [x, x+1) x [y, y+1) of the factorization's intermediate coordinates.

#include <cstdint>
#include <glm/vec4.hpp>
#include <vector>

namespace sw::compositor {

struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1); empty when x0 >= x1
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

class IntermediateImage {
 public:
  IntermediateImage() = default;
  IntermediateImage(int width, int height) { resize(width, height); }
  // Sets the size and clears every pixel.
  void resize(int width, int height);
  // Sets the size keeping the storage, without clearing (the caller clears the rows it
  // composites with clearRows, on the thread that then composites them, so the clearing is
  // spread over the threads and leaves the rows in that thread's cache).
  void reshape(int width, int height);
  void clearRows(int first, int last);

  int width() const { return mWidth; }
  int height() const { return mHeight; }
  glm::vec4* row(int y) { return mPixels.data() + static_cast<size_t>(y) * mWidth; }
  const glm::vec4* row(int y) const { return mPixels.data() + static_cast<size_t>(y) * mWidth; }
  const glm::vec4& at(int x, int y) const { return row(y)[x]; }
  const std::vector<glm::vec4>& pixels() const { return mPixels; }

  // Smallest window holding every pixel with non-zero alpha (what a codec must send).
  PixelWindow touchedWindow() const;
  // The power-of-two texture a GL warp would upload it into.
  static int textureSize(int extent);

 private:
  int mWidth = 0, mHeight = 0;
  std::vector<glm::vec4> mPixels;
};

}  // namespace sw::compositor
