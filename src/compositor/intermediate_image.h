#pragma once
// The sheared intermediate image: float pixels with associated (premultiplied) colour, as the
// compositing equations of docs/rendering-contract.md accumulate it (colour = C, a = 1 - T). Float,
// not 8-bit: faint transfer functions would lose most of their signal in 8 bits
// (docs/shear-warp.md). Pixel (x, y) covers [x, x+1) x [y, y+1) of the factorization's
// intermediate coordinates.
//
// Two layouts (docs/performance.md, "the luminance path"):
//   kRgba            four floats per pixel: r, g, b, a.
//   kLuminanceAlpha  two floats per pixel: l, a, for a transfer function of one hue (every
//                    colour a multiple s of one colour): l accumulates s as r accumulates red,
//                    and the pixel's colour is tint * l. tint is that hue scaled so that its
//                    largest channel is exactly 1 (white for a grey transfer function).
// The layout and the tint travel with the image (codecs, protocol, pipes); rgba() expands a
// pixel of either layout to the RGBA the compositing equations define.

#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

namespace sw::compositor {

struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1); empty when x0 >= x1
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

enum class PixelLayout : uint8_t { kRgba = 0, kLuminanceAlpha = 1 };
// 4 or 2.
int channelsOf(PixelLayout layout);
// "rgba", "luminance-alpha"; "unknown" for a value outside the enum (a byte off the network).
const char* pixelLayoutName(PixelLayout layout);

class IntermediateImage {
 public:
  IntermediateImage() = default;
  IntermediateImage(int width, int height, PixelLayout layout = PixelLayout::kRgba) {
    resize(width, height, layout);
  }
  // Sets the size and layout and clears every pixel.
  void resize(int width, int height, PixelLayout layout = PixelLayout::kRgba);
  // Sets the size and layout keeping the storage, without clearing (the caller clears the
  // rows it composites with clearRows, on the thread that then composites them, so the
  // clearing is spread over the threads and leaves the rows in that thread's cache).
  void reshape(int width, int height, PixelLayout layout = PixelLayout::kRgba);
  void clearRows(int first, int last);

  int width() const { return mWidth; }
  int height() const { return mHeight; }
  PixelLayout layout() const { return mLayout; }
  int channels() const { return mChannels; }
  // The hue of a luminance-alpha image (ignored, and white, for RGBA).
  const glm::vec3& tint() const { return mTint; }
  void setTint(const glm::vec3& tint) { mTint = tint; }

  // Row y: width() * channels() floats.
  float* rowData(int y) { return mSamples.data() + static_cast<size_t>(y) * rowFloats(); }
  const float* rowData(int y) const {
    return mSamples.data() + static_cast<size_t>(y) * rowFloats();
  }
  size_t rowFloats() const { return static_cast<size_t>(mWidth) * static_cast<size_t>(mChannels); }
  // Every float, row-major.
  const std::vector<float>& samples() const { return mSamples; }
  std::vector<float>& samples() { return mSamples; }
  // Row y as RGBA pixels; the image must be RGBA.
  glm::vec4* row(int y);
  const glm::vec4* row(int y) const;
  // Pixel (x, y) as premultiplied RGBA, whatever the layout.
  glm::vec4 rgba(int x, int y) const;
  float alpha(int x, int y) const {
    return rowData(y)[static_cast<size_t>(x) * mChannels + static_cast<size_t>(mChannels - 1)];
  }

  // Smallest window holding every pixel with non-zero alpha (what a codec must send).
  PixelWindow touchedWindow() const;
  // The power-of-two texture a GL warp would upload it into.
  static int textureSize(int extent);

 private:
  int mWidth = 0, mHeight = 0;
  PixelLayout mLayout = PixelLayout::kRgba;
  int mChannels = 4;
  glm::vec3 mTint{1.0f};
  std::vector<float> mSamples;
};

}  // namespace sw::compositor
