#include "core/image_io.h"

#include <png.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/little_endian.h"

namespace sw {

namespace {

// Larger images are rejected before allocating (a PNG header can claim 2^31 x 2^31).
constexpr uint64_t kMaxPngPixels = uint64_t{1} << 28;

void writeLittleEndianFloat(std::FILE* file, float value) {
  unsigned char bytes[4];
  storeLittleEndian(std::bit_cast<uint32_t>(value), bytes);
  std::fwrite(bytes, 1, 4, file);
}

}  // namespace

void writePng(const Image& image, const std::string& path) {
  if (image.empty()) fail(path, "cannot write an empty image");
  std::vector<uint8_t> bytes(image.pixels().size() * 4);
  for (size_t i = 0; i < image.pixels().size(); ++i) {
    const glm::vec4& p = image.pixels()[i];
    for (int c = 0; c < 4; ++c) bytes[4 * i + c] = quantize8(static_cast<double>(p[c]));
  }
  writeFileAtomically(path, [&](std::FILE* file) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width());
    png.height = static_cast<png_uint_32>(image.height());
    png.format = PNG_FORMAT_RGBA;
    // Frame loops write several megapixels per frame (sw-display --out): the fast setting
    // (zlib speed over size) ran 8 frames of the 8-pipe CAVE at 1024^2 in 8.5 s against
    // 13.4 s at the default, files twice the size; the pixels are the same.
    png.flags = PNG_IMAGE_FLAG_FAST;
    const int ok = png_image_write_to_stdio(&png, file, 0, bytes.data(), 0, nullptr);
    if (!ok) {
      const std::string message = png.message;
      png_image_free(&png);
      fail(path, "PNG encoding failed: " + message);
    }
  });
}

Image readPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    fail(path, std::string("cannot read PNG: ") + png.message);
  if (uint64_t{png.width} * png.height > kMaxPngPixels || png.width == 0 || png.height == 0) {
    png_image_free(&png);
    fail(path, "PNG size " + std::to_string(png.width) + "x" + std::to_string(png.height) +
                   " is empty or larger than 2^28 pixels");
  }
  png.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    fail(path, "cannot decode PNG: " + message);
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  for (size_t i = 0; i < image.pixels().size(); ++i)
    for (int c = 0; c < 4; ++c)
      image.pixels()[i][c] = static_cast<float>(bytes[4 * i + c]) / 255.0f;
  return image;
}

void writePfm(const Image& image, const std::string& path) {
  if (image.empty()) fail(path, "cannot write an empty image");
  writeFileAtomically(path, [&](std::FILE* file) {
    std::fprintf(file, "PF\n%d %d\n-1.0\n", image.width(), image.height());
    for (int y = image.height() - 1; y >= 0; --y)
      for (int x = 0; x < image.width(); ++x)
        for (int c = 0; c < 3; ++c) writeLittleEndianFloat(file, image.at(x, y)[c]);
  });
}

}  // namespace sw
