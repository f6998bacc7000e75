// Intermediate-image codecs (src/net/codec.h). The oracle for float32 is the source image
// itself, bit for bit (the codecs are lossless); for float16 it is each channel through
// binary16 and back, with the conversion itself checked against exact arithmetic in double
// (every half and every float is a double, so nearest and ties are decided exactly).
// Decoding targets are pre-filled outside the window with a NaN sentinel whose payload no
// codec produces, so a stray write shows.

#include "net/codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <glm/vec2.hpp>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "net/half_float.h"

namespace sw::net {
namespace {

using compositor::IntermediateImage;
using compositor::PixelLayout;
using compositor::PixelWindow;
using ::testing::HasSubstr;

const Codec kCodecs[] = {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window,
                         Codec::kZstdWindow};
const PixelFormat kFormats[] = {PixelFormat::kFloat32, PixelFormat::kFloat16};
const PixelLayout kLayouts[] = {PixelLayout::kRgba, PixelLayout::kLuminanceAlpha};
const float kSentinel = std::bit_cast<float>(0x7fd5a5a5u);  // a quiet NaN

bool windowed(Codec codec) { return codec != Codec::kRaw && codec != Codec::kRleImage; }

std::string nameOf(Codec codec, PixelFormat format, PixelLayout layout) {
  return std::string(codecName(codec)) + " " + pixelFormatName(format) + " " +
         compositor::pixelLayoutName(layout);
}

// One pixel's floats as stored, in layout order: n = 4 (r, g, b, a) or 2 (l, a). Compared bit
// for bit, so -0.0 and NaN payloads count.
struct Pixel {
  std::array<float, 4> v{};
  int n = 4;
};

Pixel pixelAt(const IntermediateImage& image, int x, int y) {
  Pixel p;
  p.n = image.channels();
  const float* at = image.rowData(y) + static_cast<size_t>(x) * static_cast<size_t>(p.n);
  std::copy(at, at + p.n, p.v.begin());
  return p;
}

Pixel uniformPixel(float value, int channels) {
  Pixel p;
  p.n = channels;
  std::fill(p.v.begin(), p.v.begin() + channels, value);
  return p;
}

bool sameBits(const Pixel& a, const Pixel& b) {
  return a.n == b.n &&
         std::memcmp(a.v.data(), b.v.data(), sizeof(float) * static_cast<size_t>(a.n)) == 0;
}

bool isZero(const Pixel& p) { return sameBits(p, uniformPixel(0.0f, p.n)); }

std::string text(const Pixel& p) {
  std::string values = "(", bits;
  char buffer[32];
  for (int c = 0; c < p.n; ++c) {
    std::snprintf(buffer, sizeof buffer, "%s%.9g", c ? " " : "", static_cast<double>(p.v[c]));
    values += buffer;
    std::snprintf(buffer, sizeof buffer, " %08x", std::bit_cast<uint32_t>(p.v[c]));
    bits += buffer;
  }
  return values + " |" + bits + ")";
}

std::string text(const PixelWindow& w) {
  return "[" + std::to_string(w.x0) + "," + std::to_string(w.x1) + ")x[" + std::to_string(w.y0) +
         "," + std::to_string(w.y1) + ")";
}

bool operator==(const PixelWindow& a, const PixelWindow& b) {
  return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
}

int64_t pixelCount(const PixelWindow& w) {
  return w.empty() ? 0 : int64_t{w.x1 - w.x0} * int64_t{w.y1 - w.y0};
}

// What the display must see for a source pixel: itself in float32, each channel through
// binary16 in float16 (the conversion is checked separately below).
Pixel expectedPixel(const Pixel& p, PixelFormat format) {
  if (format == PixelFormat::kFloat32) return p;
  Pixel q = p;
  for (int c = 0; c < p.n; ++c) q.v[c] = halfBitsToFloat(floatToHalfBits(p.v[c]));
  return q;
}

// Brute-force touched window: every pixel of the region not all-bits-zero (all channels of
// the layout).
PixelWindow bruteTouchedWindow(const IntermediateImage& image, const PixelWindow& region) {
  PixelWindow w{region.x1, region.y1, region.x0, region.y0};
  bool any = false;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      if (!isZero(pixelAt(image, x, y))) {
        any = true;
        w = {std::min(w.x0, x), std::min(w.y0, y), std::max(w.x1, x + 1), std::max(w.y1, y + 1)};
      }
  return any ? w : PixelWindow{region.x0, region.y0, region.x0, region.y0};
}

IntermediateImage filled(int width, int height, float value,
                         PixelLayout layout = PixelLayout::kRgba) {
  IntermediateImage image(width, height, layout);
  std::fill(image.samples().begin(), image.samples().end(), value);
  return image;
}

// Sets pixel (x, y) from RGBA numbers: as they are for RGBA, as l = r, a for luminance-alpha
// (so a test written for RGBA pixels runs on both layouts; g and b must then not be the only
// non-zero channels of a pixel that has to count as touched).
void setPixel(IntermediateImage& image, int x, int y, const glm::vec4& rgba) {
  float* p = image.rowData(y) + static_cast<size_t>(x) * static_cast<size_t>(image.channels());
  if (image.layout() == PixelLayout::kRgba) {
    for (int c = 0; c < 4; ++c) p[c] = rgba[c];
  } else {
    p[0] = rgba.r;
    p[1] = rgba.a;
  }
}

// Encodes `region` and decodes it into a sentinel-filled image of the same layout; checks the
// window the codec chose, the size bound, every pixel in the window against the oracle, and
// that nothing outside the window was written. Returns the segment for further checks.
EncodedSegment roundTrip(const IntermediateImage& source, const PixelWindow& region, Codec codec,
                         PixelFormat format) {
  SCOPED_TRACE(nameOf(codec, format, source.layout()) + " region " + text(region));
  const EncodedSegment segment = encodeRegion(source, region, codec, format);
  EXPECT_EQ(segment.layout, source.layout());
  const PixelWindow expectedWindow = windowed(codec) ? bruteTouchedWindow(source, region) : region;
  EXPECT_TRUE(segment.window == expectedWindow)
      << text(segment.window) << " vs " << text(expectedWindow);
  EXPECT_LE(segment.bytes.size(),
            maxEncodedBytes(codec, format, source.layout(), pixelCount(segment.window)));
  if (segment.window.empty()) {
    EXPECT_TRUE(segment.bytes.empty());
  }

  IntermediateImage decoded = filled(source.width(), source.height(), kSentinel, source.layout());
  decodeSegment(segment, codec, format, decoded);
  int bad = 0;
  const PixelWindow& w = segment.window;
  const Pixel sentinel = uniformPixel(kSentinel, source.channels());
  for (int y = 0; y < source.height(); ++y)
    for (int x = 0; x < source.width(); ++x) {
      const bool inside = !w.empty() && x >= w.x0 && x < w.x1 && y >= w.y0 && y < w.y1;
      const Pixel want = inside ? expectedPixel(pixelAt(source, x, y), format) : sentinel;
      const Pixel got = pixelAt(decoded, x, y);
      if (!sameBits(got, want) && ++bad <= 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << ") " << (inside ? "inside" : "outside")
                      << " the window: " << text(got) << ", want " << text(want);
      // The window codecs may leave out only pixels that are zero.
      const bool inRegion = x >= region.x0 && x < region.x1 && y >= region.y0 && y < region.y1;
      if (inRegion && !inside && !isZero(pixelAt(source, x, y)) && ++bad <= 5)
        ADD_FAILURE() << "non-zero pixel (" << x << ", " << y << ") left out of the window";
    }
  EXPECT_EQ(bad, 0);
  return segment;
}

void roundTripAll(const IntermediateImage& source, const PixelWindow& region) {
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats) roundTrip(source, region, codec, format);
}

PixelWindow whole(const IntermediateImage& image) { return {0, 0, image.width(), image.height()}; }

// A composited object's footprint: a disc whose alpha falls off towards the rim, colour
// (or luminance) premultiplied, zero outside; odd width and height catch row-length
// assumptions.
IntermediateImage discImage(int width, int height, PixelLayout layout = PixelLayout::kRgba) {
  IntermediateImage image(width, height, layout);
  const float cx = 0.45f * static_cast<float>(width), cy = 0.55f * static_cast<float>(height);
  const float radius = 0.4f * static_cast<float>(std::min(width, height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float dx = static_cast<float>(x) + 0.5f - cx, dy = static_cast<float>(y) + 0.5f - cy;
      const float r = std::sqrt(dx * dx + dy * dy) / radius;
      if (r >= 1.0f) continue;
      const float a = 1.0f - r * r * (0.5f + 0.5f * std::sin(0.3f * static_cast<float>(x)));
      setPixel(image, x, y,
               glm::vec4(a * (0.8f - 0.3f * r), a * (0.2f + 0.001f * static_cast<float>(y)),
                         a * 0.4f * r, a));
    }
  if (layout == PixelLayout::kLuminanceAlpha) image.setTint({1.0f, 0.5f, 0.25f});
  return image;
}

// Runs f and returns the sw::Error message it throws ("<no sw::Error>" if none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const sw::Error& e) {
    return e.what();
  }
  return "<no sw::Error>";
}

// Decodes into a 16x8 (by default) image of the segment's layout.
std::string decodeError(const EncodedSegment& segment, Codec codec, PixelFormat format,
                        int width = 16, int height = 8) {
  IntermediateImage image(width, height, segment.layout);
  return errorOf([&] { decodeSegment(segment, codec, format, image); });
}

bool sameSamples(const IntermediateImage& a, const IntermediateImage& b) {
  return a.layout() == b.layout() && a.samples().size() == b.samples().size() &&
         std::memcmp(a.samples().data(), b.samples().data(), a.samples().size() * sizeof(float)) ==
             0;
}

TEST(Codec, NamesParseBackAndSizes) {
  // Oracle: the names the header lists, and C numbers of 4 or 2 bytes per pixel.
  const char* names[] = {"raw", "rle-image", "rle-window", "lz4-window", "zstd-window"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_STREQ(codecName(kCodecs[i]), names[i]);
    EXPECT_EQ(parseCodec(names[i]), kCodecs[i]);
  }
  EXPECT_FALSE(parseCodec("rle"));
  EXPECT_FALSE(parseCodec("RAW"));
  EXPECT_FALSE(parseCodec(""));
  EXPECT_STREQ(codecName(static_cast<Codec>(17)), "unknown");
  EXPECT_STREQ(pixelFormatName(PixelFormat::kFloat32), "float32");
  EXPECT_STREQ(pixelFormatName(PixelFormat::kFloat16), "float16");
  EXPECT_EQ(parsePixelFormat("float32"), PixelFormat::kFloat32);
  EXPECT_EQ(parsePixelFormat("float16"), PixelFormat::kFloat16);
  EXPECT_FALSE(parsePixelFormat("half"));
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat32, PixelLayout::kRgba), 16u);
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat16, PixelLayout::kRgba), 8u);
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat32, PixelLayout::kLuminanceAlpha), 8u);
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat16, PixelLayout::kLuminanceAlpha), 4u);
  EXPECT_EQ(maxEncodedBytes(Codec::kRaw, PixelFormat::kFloat32, PixelLayout::kLuminanceAlpha, 10),
            80u);
  EXPECT_EQ(maxEncodedBytes(Codec::kRaw, PixelFormat::kFloat16, PixelLayout::kLuminanceAlpha, 10),
            40u);
  EXPECT_THAT(errorOf([] {
                maxEncodedBytes(Codec::kRaw, PixelFormat::kFloat32, static_cast<PixelLayout>(2), 1);
              }),
              HasSubstr("unknown pixel layout 2"));
}

TEST(Codec, EmptyRegionGivesEmptyWindowAndNoBytes) {
  // Oracle: an empty region has no pixels to send.
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage image = filled(9, 7, 0.5f, layout);
    for (const PixelWindow region :
         {PixelWindow{3, 4, 3, 4}, PixelWindow{0, 0, 9, 0}, PixelWindow{2, 1, 2, 7}}) {
      for (const Codec codec : kCodecs)
        for (const PixelFormat format : kFormats) {
          const EncodedSegment s = roundTrip(image, region, codec, format);
          EXPECT_TRUE(s.window.empty());
          EXPECT_TRUE(s.bytes.empty());
        }
    }
    EXPECT_EQ(maxEncodedBytes(Codec::kZstdWindow, PixelFormat::kFloat32, layout, 0), 0u);
  }
}

TEST(Codec, UntouchedRegion) {
  // Oracle: the region holds only zero pixels (the image has colour elsewhere), so the
  // window codecs send nothing while raw and rle-image send the whole region as zeros.
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(20, 10, layout);
    setPixel(image, 1, 1, glm::vec4(0.25f));
    setPixel(image, 18, 8, glm::vec4(0.5f));
    const PixelWindow region{4, 2, 15, 7};
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment s = roundTrip(image, region, codec, format);
        if (windowed(codec)) {
          EXPECT_TRUE(s.window.empty());
          EXPECT_TRUE(s.bytes.empty());
        } else {
          EXPECT_FALSE(s.bytes.empty());
        }
      }
    // A single zero run: varint 55, varint 0, whatever the layout.
    const EncodedSegment rle = encodeRegion(image, region, Codec::kRleImage, PixelFormat::kFloat32);
    EXPECT_EQ(rle.bytes, (std::vector<uint8_t>{55, 0}));
  }
}

TEST(Codec, FullImageEveryPixelNonZero) {
  // Oracle: the source; every pixel is opaque, so every window is the whole image.
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(33, 17, layout);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        setPixel(image, x, y, glm::vec4(u(rng), u(rng), u(rng), 1));
    roundTripAll(image, whole(image));
  }
}

TEST(Codec, OnePixelWindow) {
  // Oracle: one non-zero pixel, in each corner and in the middle: the window is that pixel.
  for (const PixelLayout layout : kLayouts)
    for (const glm::ivec2 at : {glm::ivec2(0, 0), glm::ivec2(14, 0), glm::ivec2(0, 10),
                                glm::ivec2(14, 10), glm::ivec2(7, 5)}) {
      IntermediateImage image(15, 11, layout);
      setPixel(image, at.x, at.y, glm::vec4(0.1f, 0.2f, 0.3f, 0.75f));
      for (const Codec codec : kCodecs)
        for (const PixelFormat format : kFormats) {
          const EncodedSegment s = roundTrip(image, whole(image), codec, format);
          if (windowed(codec)) {
            EXPECT_EQ(pixelCount(s.window), 1);
          }
        }
    }
}

TEST(Codec, OnlyLuminanceOrOnlyAlphaIsTouched) {
  // Oracle: codec.h, a pixel is touched when any of its C floats is non-zero. A
  // luminance-alpha pixel with l alone (alpha 0) or a alone must stay in the window.
  for (const int channel : {0, 1}) {
    IntermediateImage image(9, 5, PixelLayout::kLuminanceAlpha);
    image.rowData(2)[3 * 2 + channel] = 0.375f;
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment s = roundTrip(image, whole(image), codec, format);
        if (windowed(codec)) {
          EXPECT_TRUE(s.window == (PixelWindow{3, 2, 4, 3})) << text(s.window);
        }
      }
  }
}

TEST(Codec, RealisticDiscImage) {
  // Oracle: the source; a 257x131 disc of varying alpha on zero background.
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage image = discImage(257, 131, layout);
    roundTripAll(image, whole(image));
    // The window codecs send less than the whole image's raw bytes.
    const size_t raw =
        encodeRegion(image, whole(image), Codec::kRaw, PixelFormat::kFloat32).bytes.size();
    EXPECT_EQ(raw, 257u * 131u * (layout == PixelLayout::kRgba ? 16u : 8u));
    for (const Codec codec :
         {Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window, Codec::kZstdWindow})
      EXPECT_LT(encodeRegion(image, whole(image), codec, PixelFormat::kFloat32).bytes.size(), raw)
          << codecName(codec);
  }
}

TEST(Codec, SubRegionsLeaveTheRestAlone) {
  // Oracle: the source inside the window, the sentinel everywhere else (roundTrip checks
  // both); regions cut through the disc, touch its edge, and miss it.
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage image = discImage(257, 131, layout);
    for (const PixelWindow region :
         {PixelWindow{0, 0, 257, 40}, PixelWindow{0, 40, 257, 41}, PixelWindow{100, 30, 101, 100},
          PixelWindow{60, 50, 200, 90}, PixelWindow{250, 0, 257, 131},
          PixelWindow{0, 120, 257, 131}, PixelWindow{3, 5, 4, 6}})
      roundTripAll(image, region);
  }
}

TEST(Codec, SectionsDecodeIntoOneImage) {
  // Oracle: the whole source image. Ranks encode contiguous row ranges (odd counts catch
  // partition bugs); the display decodes every section into one zeroed image.
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage image = discImage(101, 77, layout);
    for (const int sections : {1, 2, 3, 4, 7}) {
      for (const Codec codec : kCodecs) {
        IntermediateImage decoded(image.width(), image.height(), layout);
        for (int s = 0; s < sections; ++s) {
          const PixelWindow region{0, image.height() * s / sections, image.width(),
                                   image.height() * (s + 1) / sections};
          decodeSegment(encodeRegion(image, region, codec, PixelFormat::kFloat32), codec,
                        PixelFormat::kFloat32, decoded);
        }
        EXPECT_TRUE(sameSamples(decoded, image))
            << nameOf(codec, PixelFormat::kFloat32, layout) << " " << sections << " sections";
      }
    }
  }
}

TEST(Codec, Float32KeepsEveryBit) {
  // Oracle: the source bits. -0.0 alone in a pixel is not a zero pixel (bits differ), and
  // denormals, infinities and NaN payloads must come through untouched, in every channel of
  // either layout.
  const float values[] = {-0.0f,
                          std::numeric_limits<float>::denorm_min(),
                          -std::numeric_limits<float>::denorm_min(),
                          std::bit_cast<float>(0x007fffffu),
                          std::numeric_limits<float>::min(),
                          std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(),
                          std::bit_cast<float>(0x7fc00001u),
                          std::bit_cast<float>(0xff812345u),
                          1e-30f,
                          0.1f};
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(6, 3, layout);
    const int channels = image.channels();
    int i = 0;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 6; x += 2)
        for (int c = 0; c < channels; ++c, ++i) image.rowData(y)[x * channels + c] = values[i % 12];
    image.rowData(1)[5 * channels + 1] = -0.0f;
    for (const Codec codec : kCodecs) {
      const EncodedSegment s = roundTrip(image, whole(image), codec, PixelFormat::kFloat32);
      if (windowed(codec)) {
        EXPECT_EQ(s.window.x1, 6) << "the -0.0 pixel is part of the window";
      }
    }
  }
}

TEST(Codec, WireBytesAreLittleEndianAndTheRleLayoutIsAsDocumented) {
  // Oracle: IEEE 754 encodings written out by hand (1.0f = 0x3f800000, 0.5 in binary16 =
  // 0x3800) and the token layout of codec.h.
  IntermediateImage image(3, 1);
  image.row(0)[1] = glm::vec4(1.0f, 0.0f, 0.0f, 0.5f);
  const EncodedSegment raw = encodeRegion(image, {1, 0, 2, 1}, Codec::kRaw, PixelFormat::kFloat32);
  EXPECT_EQ(raw.bytes,
            (std::vector<uint8_t>{0, 0, 0x80, 0x3f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x3f}));
  const EncodedSegment half = encodeRegion(image, {1, 0, 2, 1}, Codec::kRaw, PixelFormat::kFloat16);
  EXPECT_EQ(half.bytes, (std::vector<uint8_t>{0, 0x3c, 0, 0, 0, 0, 0, 0x38}));
  const EncodedSegment rle =
      encodeRegion(image, whole(image), Codec::kRleImage, PixelFormat::kFloat16);
  EXPECT_EQ(rle.bytes, (std::vector<uint8_t>{1, 1, 0, 0x3c, 0, 0, 0, 0, 0, 0x38, 1, 0}));
  // A pixel that rounds to +0 in binary16 is a zero pixel of the float16 stream.
  image.row(0)[2] = glm::vec4(1e-9f, 0.0f, 0.0f, 0.0f);
  EXPECT_EQ(encodeRegion(image, whole(image), Codec::kRleImage, PixelFormat::kFloat16).bytes,
            rle.bytes);
  // 300 zero pixels then one literal: varint 300 = 0xac 0x02.
  IntermediateImage wide(301, 1);
  wide.row(0)[300] = glm::vec4(1.0f, 0.0f, 0.0f, 0.5f);
  const EncodedSegment run =
      encodeRegion(wide, whole(wide), Codec::kRleImage, PixelFormat::kFloat16);
  EXPECT_EQ(run.bytes, (std::vector<uint8_t>{0xac, 0x02, 1, 0, 0x3c, 0, 0, 0, 0, 0, 0x38}));
}

TEST(Codec, LuminanceAlphaWireBytesAreLAndAOnly) {
  // Oracle: codec.h's wire data for luminance-alpha, written out by hand: a pixel is l then a
  // (1.0f = 0x3f800000, 0.5f = 0x3f000000; in binary16 0x3c00 and 0x3800), 8 or 4 bytes; the
  // tint is not in the pixels. The byte planes hold byte k of number 2p + c at k * 2N + 2p + c.
  IntermediateImage image(3, 1, PixelLayout::kLuminanceAlpha);
  image.setTint({0.25f, 1.0f, 0.5f});
  image.rowData(0)[2] = 1.0f;
  image.rowData(0)[3] = 0.5f;
  const EncodedSegment raw = encodeRegion(image, {1, 0, 2, 1}, Codec::kRaw, PixelFormat::kFloat32);
  EXPECT_EQ(raw.layout, PixelLayout::kLuminanceAlpha);
  EXPECT_EQ(raw.bytes, (std::vector<uint8_t>{0, 0, 0x80, 0x3f, 0, 0, 0, 0x3f}));
  const EncodedSegment half = encodeRegion(image, {1, 0, 2, 1}, Codec::kRaw, PixelFormat::kFloat16);
  EXPECT_EQ(half.bytes, (std::vector<uint8_t>{0, 0x3c, 0, 0x38}));
  const EncodedSegment rle =
      encodeRegion(image, whole(image), Codec::kRleImage, PixelFormat::kFloat16);
  EXPECT_EQ(rle.bytes, (std::vector<uint8_t>{1, 1, 0, 0x3c, 0, 0x38, 1, 0}));
  // A pixel whose l and a both round to +0 in binary16 is a zero pixel of the float16 stream.
  image.rowData(0)[4] = 1e-9f;
  image.rowData(0)[5] = 2e-8f;
  EXPECT_EQ(encodeRegion(image, whole(image), Codec::kRleImage, PixelFormat::kFloat16).bytes,
            rle.bytes);
  // Two pixels (1, 0.5) and (0.5, 1) in float16 planes: the low bytes of the 4 numbers (all
  // 0), then their high bytes.
  IntermediateImage two(2, 1, PixelLayout::kLuminanceAlpha);
  two.samples() = {1.0f, 0.5f, 0.5f, 1.0f};
  const EncodedSegment planes =
      encodeRegion(two, whole(two), Codec::kZstdWindow, PixelFormat::kFloat16);
  const std::vector<uint8_t> expected = {0, 0, 0, 0, 0x3c, 0x38, 0x38, 0x3c};
  std::vector<uint8_t> unpacked(expected.size());
  ASSERT_EQ(
      ZSTD_decompress(unpacked.data(), unpacked.size(), planes.bytes.data(), planes.bytes.size()),
      expected.size());
  EXPECT_EQ(unpacked, expected);
}

TEST(Codec, Float16ZeroPixelsAreExactlyThoseThatRoundToPlusZero) {
  // Oracle: expectedPixel (each channel through binary16). The RLE decides "zero pixel" from
  // the floats; right at the threshold a wrong decision would drop a non-zero half: 2^-25
  // rounds to +0, the next float up to the smallest subnormal, a negative tiny value to -0.
  const uint32_t bits[] = {0x33000000u, 0x33000001u, 0x32ffffffu, 0x80000001u,
                           0x00000001u, 0x337fffffu, 0x33800000u, 0x80000000u};
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(8, 8, layout);
    const int channels = image.channels();
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        if ((x + y) % 3 == 0)
          image.rowData(y)[x * channels + x % channels] =
              std::bit_cast<float>(bits[(x + 3 * y) % 8]);
    for (const Codec codec : kCodecs) roundTrip(image, whole(image), codec, PixelFormat::kFloat16);
  }
}

// The value of a binary16 bit pattern in exact double arithmetic, from the IEEE 754
// definition (independent of half_float.h).
double halfValue(uint16_t h) {
  const int sign = h >> 15, exponent = (h >> 10) & 31, mantissa = h & 1023;
  const double magnitude =
      exponent == 0 ? std::ldexp(mantissa, -24) : std::ldexp(1024 + mantissa, exponent - 25);
  return sign ? -magnitude : magnitude;
}

TEST(HalfFloat, EveryHalfConvertsExactlyAndBack) {
  // Oracle: halfValue() for finite halves; inf and NaN keep their class and sign. Every
  // half is representable in float, so float -> half must return the same bits (NaNs aside:
  // they become quiet NaNs).
  for (uint32_t bits = 0; bits < 65536; ++bits) {
    const uint16_t h = static_cast<uint16_t>(bits);
    const float f = halfBitsToFloat(h);
    const int exponent = (h >> 10) & 31;
    if (exponent == 31 && (h & 1023) != 0) {
      ASSERT_TRUE(std::isnan(f)) << bits;
      ASSERT_EQ(std::signbit(f), (h >> 15) != 0) << bits;
      const uint16_t back = floatToHalfBits(f);
      ASSERT_EQ(back & 0xfe00u, (h & 0x8000u) | 0x7e00u) << bits;
      ASSERT_EQ(back & 0x1ffu, h & 0x1ffu) << bits;
      continue;
    }
    if (exponent == 31) {
      ASSERT_TRUE(std::isinf(f)) << bits;
    } else {
      ASSERT_EQ(static_cast<double>(f), halfValue(h)) << bits;
    }
    ASSERT_EQ(std::signbit(f), (h >> 15) != 0) << bits;
    ASSERT_EQ(floatToHalfBits(f), h) << bits;
  }
}

// The binary16 a float must round to, decided in double: the nearest of the two finite
// halves around |x|, ties to the even pattern, infinity from 65520 (halfway to 2^16) up.
uint16_t nearestHalf(float x) {
  const double magnitude = std::fabs(static_cast<double>(x));
  const auto withSign = [&](int bits) {
    return static_cast<uint16_t>((std::signbit(x) ? 0x8000 : 0) | bits);
  };
  if (magnitude >= 65520.0) return withSign(0x7c00);
  // Positive finite halves are increasing in their bit patterns 0..0x7bff.
  uint16_t lo = 0, hi = 0x7bff;
  while (hi - lo > 1) {
    const uint16_t mid = static_cast<uint16_t>((lo + hi) / 2);
    (halfValue(mid) <= magnitude ? lo : hi) = mid;
  }
  if (halfValue(hi) <= magnitude) lo = hi;
  if (lo == 0x7bff || halfValue(lo) == magnitude) return withSign(lo);
  const uint16_t up = static_cast<uint16_t>(lo + 1);
  const double below = magnitude - halfValue(lo), above = halfValue(up) - magnitude;
  if (below < above) return withSign(lo);
  if (above < below) return withSign(up);
  return withSign((lo & 1) ? up : lo);
}

TEST(HalfFloat, RoundsToNearestEven) {
  // Oracle: nearestHalf() above. Inputs: every float that is a tie between two halves, one
  // float-ulp either side of it, and random bit patterns over the whole float range.
  std::vector<float> inputs;
  for (uint32_t h = 0; h < 0x7c00; ++h) {
    const float tie = static_cast<float>(
        (halfValue(static_cast<uint16_t>(h)) + halfValue(static_cast<uint16_t>(h + 1))) / 2.0);
    for (const float f : {tie, std::nextafter(tie, 0.0f), std::nextafter(tie, 1e30f)})
      inputs.insert(inputs.end(), {f, -f});
  }
  std::mt19937 rng(11);
  for (int i = 0; i < 400000; ++i) {
    const float f = std::bit_cast<float>(static_cast<uint32_t>(rng()));
    if (!std::isnan(f)) inputs.push_back(f);
  }
  int bad = 0;
  for (const float f : inputs) {
    const uint16_t got = floatToHalfBits(f), want = nearestHalf(f);
    if (got != want && ++bad <= 10)
      ADD_FAILURE() << "float " << std::bit_cast<uint32_t>(f) << " (" << static_cast<double>(f)
                    << "): half " << got << ", want " << want;
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(floatToHalfBits(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(floatToHalfBits(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(floatToHalfBits(-0.0f), 0x8000);
  // NaNs whose payload sits only in the low bits must not turn into infinity.
  EXPECT_EQ(floatToHalfBits(std::bit_cast<float>(0x7f800001u)), 0x7e00);
  EXPECT_EQ(floatToHalfBits(std::bit_cast<float>(0xff800001u)), 0xfe00);
}

TEST(Codec, Float16ErrorBound) {
  // Oracle: the source values. Round to nearest with 11 significant bits errs by at most
  // half an ulp, 2^-11 relative, for values in the normal half range; values that are halves
  // come back exactly. Every channel of either layout.
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(64, 64, layout);
    const int channels = image.channels();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> logMagnitude(-14.0, std::log2(65504.0));
    std::uniform_int_distribution<int> halfBits(0, 0x7bff);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < channels; ++c)
          image.rowData(y)[x * channels + c] =
              y < 32 ? static_cast<float>(std::exp2(logMagnitude(rng))) *
                           (c == 1 && x % 2 ? -1.0f : 1.0f)
                     : halfBitsToFloat(static_cast<uint16_t>(halfBits(rng)));
    for (const Codec codec : kCodecs) {
      const EncodedSegment s = encodeRegion(image, whole(image), codec, PixelFormat::kFloat16);
      IntermediateImage decoded(64, 64, layout);
      decodeSegment(s, codec, PixelFormat::kFloat16, decoded);
      double worst = 0.0;
      int inexact = 0;
      for (int y = 0; y < 64; ++y)
        for (int i = 0; i < 64 * channels; ++i) {
          const double want = static_cast<double>(image.rowData(y)[i]);
          const double got = static_cast<double>(decoded.rowData(y)[i]);
          if (y < 32) {
            worst = std::max(worst, std::fabs(got - want) / std::fabs(want));
          } else if (got != want) {
            ++inexact;
          }
        }
      const std::string name = nameOf(codec, PixelFormat::kFloat16, layout);
      EXPECT_LE(worst, std::ldexp(1.0, -11)) << name;
      EXPECT_GT(worst, std::ldexp(1.0, -13)) << "the values should not all be halves";
      EXPECT_EQ(inexact, 0) << name;
    }
  }
}

TEST(Codec, RandomSparseImagesAndRegions) {
  // Oracle: the source (roundTrip). 200 images per layout of random size and density (runs
  // of non-zero pixels, single specks, empty rows), random regions inside them.
  for (const PixelLayout layout : kLayouts) {
    std::mt19937 rng(20240601);
    for (int trial = 0; trial < 200; ++trial) {
      const int width = 1 + static_cast<int>(rng() % 70), height = 1 + static_cast<int>(rng() % 40);
      IntermediateImage image(width, height, layout);
      const double density = std::uniform_real_distribution<double>(0.0, 0.6)(rng);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          if (u(rng) < density) {
            const float a = static_cast<float>(u(rng));
            setPixel(
                image, x, y,
                glm::vec4(a * static_cast<float>(u(rng)), 0.0f, a * static_cast<float>(u(rng)), a));
          }
      const int x0 = static_cast<int>(rng() % static_cast<unsigned>(width + 1));
      const int y0 = static_cast<int>(rng() % static_cast<unsigned>(height + 1));
      const int x1 = x0 + static_cast<int>(rng() % static_cast<unsigned>(width - x0 + 1));
      const int y1 = y0 + static_cast<int>(rng() % static_cast<unsigned>(height - y0 + 1));
      SCOPED_TRACE("trial " + std::to_string(trial));
      roundTripAll(image, {x0, y0, x1, y1});
      roundTripAll(image, whole(image));
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(Codec, WorstCaseSizesStayWithinTheBound) {
  // Oracle: maxEncodedBytes. Alternating zero and non-zero pixels is RLE's worst case per
  // token; random bits are incompressible for LZ4 and zstd.
  for (const PixelLayout layout : kLayouts) {
    IntermediateImage image(257, 33, layout);
    std::mt19937 rng(5);
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if ((x + y) % 2)
          for (int c = 0; c < image.channels(); ++c)
            image.rowData(y)[x * image.channels() + c] =
                std::bit_cast<float>(static_cast<uint32_t>(rng()) & 0x3fffffffu);
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        for (const PixelWindow region : {whole(image), PixelWindow{1, 0, 2, 1},
                                         PixelWindow{0, 0, 2, 1}, PixelWindow{0, 0, 3, 1}}) {
          const EncodedSegment s = encodeRegion(image, region, codec, format);
          EXPECT_LE(s.bytes.size(), maxEncodedBytes(codec, format, layout, pixelCount(s.window)))
              << nameOf(codec, format, layout) << " " << text(region);
        }
      }
  }
}

TEST(Codec, ConcurrentEncodersAgreeWithSerial) {
  // Oracle: the bytes of a serial encode. Threads encode sections at the same time, as
  // ranks' threads do; any shared state would show as different bytes (or under TSan).
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage image = discImage(257, 131, layout);
    for (const Codec codec : kCodecs) {
      std::vector<EncodedSegment> serial(8), parallel(8);
      const auto region = [&](int s) {
        return PixelWindow{0, image.height() * s / 8, image.width(), image.height() * (s + 1) / 8};
      };
      for (int s = 0; s < 8; ++s)
        serial[static_cast<size_t>(s)] =
            encodeRegion(image, region(s), codec, PixelFormat::kFloat16);
      std::vector<std::thread> threads;
      for (int s = 0; s < 8; ++s)
        threads.emplace_back([&, s] {
          parallel[static_cast<size_t>(s)] =
              encodeRegion(image, region(s), codec, PixelFormat::kFloat16);
        });
      for (std::thread& t : threads) t.join();
      for (size_t s = 0; s < 8; ++s) EXPECT_EQ(serial[s].bytes, parallel[s].bytes) << s;
    }
  }
}

TEST(Codec, ReusedSegmentAndScratchMatchFreshCalls) {
  // Oracle: the by-value calls, which start from nothing. One segment and one scratch per
  // side go through large, small, empty and large again, switching layouts on the way (stale
  // bytes beyond a shorter result, a scratch larger than the window, or one grown for the
  // other layout, must not leak into the output).
  const PixelLayout la = PixelLayout::kLuminanceAlpha, rgba = PixelLayout::kRgba;
  const IntermediateImage bigRgba = discImage(257, 131, rgba), bigLa = discImage(257, 131, la);
  const IntermediateImage smallRgba = discImage(23, 9, rgba), smallLa = discImage(23, 9, la);
  const IntermediateImage noneRgba(40, 40, rgba), noneLa(40, 40, la);
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats) {
      EncodedSegment segment;
      CodecScratch encodeScratch, decodeScratch;
      for (const IntermediateImage* image : {&bigRgba, &smallLa, &noneRgba, &smallRgba, &bigLa,
                                             &noneLa, &bigRgba, &smallLa, &bigLa}) {
        encodeRegion(*image, whole(*image), codec, format, segment, encodeScratch);
        const EncodedSegment fresh = encodeRegion(*image, whole(*image), codec, format);
        const std::string name =
            nameOf(codec, format, image->layout()) + " " + std::to_string(image->width());
        EXPECT_TRUE(segment.window == fresh.window) << name;
        EXPECT_EQ(segment.layout, image->layout()) << name;
        EXPECT_EQ(segment.bytes, fresh.bytes) << name;
        IntermediateImage reused(image->width(), image->height(), image->layout());
        IntermediateImage once(image->width(), image->height(), image->layout());
        decodeSegment(segment, codec, format, reused, decodeScratch);
        decodeSegment(fresh, codec, format, once);
        EXPECT_TRUE(sameSamples(reused, once)) << name;
      }
    }
}

TEST(Codec, WrongLayoutIsRefusedBeforeAnythingIsWritten) {
  // Oracle: codec.h. The layout is not in the bytes, so the segment carries it in memory and
  // decoding into an image of the other layout is refused, for every codec and format, with
  // the image untouched (the sentinel everywhere), even where the byte count would fit.
  for (const PixelLayout layout : kLayouts) {
    const PixelLayout other =
        layout == PixelLayout::kRgba ? PixelLayout::kLuminanceAlpha : PixelLayout::kRgba;
    const IntermediateImage source = discImage(41, 23, layout);
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        SCOPED_TRACE(nameOf(codec, format, layout));
        const EncodedSegment s = encodeRegion(source, whole(source), codec, format);
        IntermediateImage wrong = filled(41, 23, kSentinel, other);
        EXPECT_THAT(errorOf([&] { decodeSegment(s, codec, format, wrong); }),
                    HasSubstr(std::string("the image to decode into is ") +
                              compositor::pixelLayoutName(other)));
        const IntermediateImage untouched = filled(41, 23, kSentinel, other);
        EXPECT_TRUE(sameSamples(wrong, untouched));
      }
  }
  // Why the check, and not the byte count: this 2-pixel rle stream is valid in both layouts,
  // as one RGBA literal and a zero pixel or as two luminance-alpha literals of other values.
  const std::vector<uint8_t> stream = {0, 1, 0, 0, 0x80, 0x3f, 0, 0, 0, 0x3f,
                                       0, 1, 0, 0, 0x80, 0x3e, 0, 0, 1, 0};
  const PixelWindow w{0, 0, 2, 1};
  IntermediateImage asRgba(2, 1, PixelLayout::kRgba), asLa(2, 1, PixelLayout::kLuminanceAlpha);
  decodeSegment({w, stream, PixelLayout::kRgba}, Codec::kRleWindow, PixelFormat::kFloat32, asRgba);
  decodeSegment({w, stream, PixelLayout::kLuminanceAlpha}, Codec::kRleWindow, PixelFormat::kFloat32,
                asLa);
  const auto bits = [](const IntermediateImage& image) {
    std::vector<uint32_t> out;
    for (const float f : image.samples()) out.push_back(std::bit_cast<uint32_t>(f));
    return out;
  };
  EXPECT_EQ(bits(asRgba), (std::vector<uint32_t>{0x3f800000u, 0x3f000000u, 0x00000100u, 0x00003e80u,
                                                 0, 0, 0, 0}));
  EXPECT_EQ(bits(asLa),
            (std::vector<uint32_t>{0x3f800000u, 0x3f000000u, 0x3e800000u, 0x00010000u}));
  EXPECT_THAT(errorOf([&] {
                decodeSegment({w, stream, PixelLayout::kLuminanceAlpha}, Codec::kRleWindow,
                              PixelFormat::kFloat32, asRgba);
              }),
              HasSubstr("float32 luminance-alpha segment [0,2)x[0,1): the image to decode into "
                        "is rgba"));
}

// A valid segment of a 16x8 image with a few touched pixels, for corrupting.
EncodedSegment validSegment(Codec codec, PixelFormat format,
                            PixelLayout layout = PixelLayout::kRgba) {
  IntermediateImage image(16, 8, layout);
  for (int x = 2; x < 14; ++x) setPixel(image, x, 3, glm::vec4(0.5f, 0.25f, 0.125f, 0.75f));
  setPixel(image, 4, 5, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  return encodeRegion(image, whole(image), codec, format);
}

TEST(CodecMalformed, TruncatedBytes) {
  // Oracle: any strict prefix of a valid segment is missing data, and the message says so.
  for (const PixelLayout layout : kLayouts)
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment valid = validSegment(codec, format, layout);
        for (const size_t keep :
             {valid.bytes.size() - 1, valid.bytes.size() / 2, size_t{1}, size_t{0}}) {
          EncodedSegment s = valid;
          s.bytes.resize(keep);
          SCOPED_TRACE(nameOf(codec, format, layout) + " keeping " + std::to_string(keep) + " of " +
                       std::to_string(valid.bytes.size()));
          IntermediateImage image(16, 8, layout);
          EXPECT_THROW(decodeSegment(s, codec, format, image), sw::Error);
          EXPECT_THAT(decodeError(s, codec, format), HasSubstr("truncated"));
        }
      }
}

TEST(CodecMalformed, TrailingBytes) {
  // Oracle: a valid segment with one or more bytes appended has bytes left over.
  for (const PixelLayout layout : kLayouts) {
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats)
        for (const std::vector<uint8_t>& extra :
             {std::vector<uint8_t>{0}, std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
          EncodedSegment s = validSegment(codec, format, layout);
          s.bytes.insert(s.bytes.end(), extra.begin(), extra.end());
          SCOPED_TRACE(nameOf(codec, format, layout));
          EXPECT_THAT(decodeError(s, codec, format), HasSubstr("trailing"));
        }
    EncodedSegment empty{{3, 3, 3, 5}, {0}, layout};
    EXPECT_THAT(decodeError(empty, Codec::kLz4Window, PixelFormat::kFloat32),
                HasSubstr("trailing"));
  }
}

TEST(CodecMalformed, RleRunsPastTheWindow) {
  // Oracle: the window has 4 pixels; runs that claim more go past its end. A literal pixel is
  // bytesPerPixel bytes of the segment's layout.
  const PixelWindow w{0, 0, 2, 2};
  for (const PixelLayout l : kLayouts)
    for (const Codec codec : {Codec::kRleImage, Codec::kRleWindow}) {
      SCOPED_TRACE(compositor::pixelLayoutName(l));
      EXPECT_THAT(decodeError({w, {5, 0}, l}, codec, PixelFormat::kFloat32),
                  HasSubstr("zero run at offset 0 runs past the end"));
      EXPECT_THAT(decodeError({w, {0, 5}, l}, codec, PixelFormat::kFloat32),
                  HasSubstr("literal run at offset 1 runs past the end"));
      EXPECT_THAT(decodeError({w, {3, 2}, l}, codec, PixelFormat::kFloat16),
                  HasSubstr("literal run at offset 1 runs past the end"));
      // A run too long only once several tokens are added up.
      for (const PixelFormat format : kFormats) {
        const size_t bpp = bytesPerPixel(format, l);
        std::vector<uint8_t> tokens = {1, 1};
        tokens.insert(tokens.end(), bpp, 0x11);
        tokens.insert(tokens.end(), {1, 2});
        EXPECT_THAT(
            decodeError({w, tokens, l}, codec, format),
            HasSubstr("literal run at offset " + std::to_string(bpp + 3) + " runs past the end"));
        // A literal run that fits the window but not the bytes: one pixel's bytes short.
        std::vector<uint8_t> shortLiterals = {0, 4};
        shortLiterals.insert(shortLiterals.end(), 3 * bpp, 0x22);
        EXPECT_THAT(decodeError({w, shortLiterals, l}, codec, format), HasSubstr("truncated"));
        shortLiterals.insert(shortLiterals.end(), bpp, 0x22);
        EXPECT_THAT(decodeError({w, shortLiterals, l}, codec, format), HasSubstr("<no sw::Error>"));
      }
      EXPECT_THAT(decodeError({w, {4, 0, 1, 0}, l}, codec, PixelFormat::kFloat32),
                  HasSubstr("2 trailing bytes"));
      EXPECT_THAT(decodeError({w, {0, 0, 4, 0}, l}, codec, PixelFormat::kFloat32),
                  HasSubstr("covers no pixel"));
      // Huge varints are rejected by value before any allocation or copy.
      EXPECT_THAT(
          decodeError({w, {0xff, 0xff, 0xff, 0xff, 0x0f, 0}, l}, codec, PixelFormat::kFloat32),
          HasSubstr("runs past the end"));
    }
}

TEST(CodecMalformed, VarintOverflow) {
  // Oracle: LEB128 needs at most 10 bytes for 64 bits, and the 10th holds only bit 63.
  const PixelWindow w{0, 0, 2, 2};
  std::vector<uint8_t> tooLong(10, 0x80);
  tooLong.push_back(0);
  EXPECT_THAT(decodeError({w, tooLong}, Codec::kRleWindow, PixelFormat::kFloat32),
              HasSubstr("longer than 10 bytes"));
  std::vector<uint8_t> overflow(9, 0x80);
  overflow.push_back(0x02);
  EXPECT_THAT(decodeError({w, overflow}, Codec::kRleImage, PixelFormat::kFloat32),
              HasSubstr("overflows 64 bits"));
  EXPECT_THAT(decodeError({w, {0x80, 0x80}}, Codec::kRleImage, PixelFormat::kFloat32),
              HasSubstr("truncated"));
}

TEST(CodecMalformed, WindowNotInsideTheImage) {
  // Oracle: the image is 16x8; each window breaks one rule.
  const std::vector<uint8_t> bytes(16, 0);
  struct Case {
    PixelWindow window;
    const char* message;
  };
  for (const Case& c :
       {Case{{-1, 0, 0, 1}, "negative"}, Case{{0, -3, 1, -2}, "negative"},
        Case{{5, 0, 4, 1}, "x1 < x0"}, Case{{0, 5, 1, 4}, "y1 < y0"},
        Case{{15, 0, 17, 1}, "outside the 16x8 image"},
        Case{{0, 7, 1, 9}, "outside the 16x8 image"}, Case{{20, 20, 20, 20}, "outside"}})
    for (const PixelLayout layout : kLayouts)
      for (const Codec codec : kCodecs)
        for (const PixelFormat format : kFormats) {
          IntermediateImage image(16, 8, layout);
          EXPECT_THROW(decodeSegment({c.window, bytes, layout}, codec, format, image), sw::Error);
          EXPECT_THAT(decodeError({c.window, bytes, layout}, codec, format), HasSubstr(c.message))
              << nameOf(codec, format, layout) << " " << text(c.window);
        }
}

TEST(CodecMalformed, CompressedGarbageAndWrongSizes) {
  // Oracle: random bytes are not a valid LZ4 block or zstd frame; a valid block decodes to
  // the size it was made from, which is not another window's size.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<uint8_t> garbage(1 + rng() % 200);
    for (uint8_t& b : garbage) b = static_cast<uint8_t>(rng());
    for (const PixelLayout layout : kLayouts) {
      EXPECT_THAT(
          decodeError({{0, 0, 16, 8}, garbage, layout}, Codec::kLz4Window, PixelFormat::kFloat32),
          HasSubstr("lz4"));
      EXPECT_THAT(
          decodeError({{0, 0, 16, 8}, garbage, layout}, Codec::kZstdWindow, PixelFormat::kFloat32),
          HasSubstr("zstd"));
    }
  }
  for (const PixelLayout layout : kLayouts)
    for (const PixelFormat format : kFormats) {
      SCOPED_TRACE(compositor::pixelLayoutName(layout));
      EncodedSegment lz4 = validSegment(Codec::kLz4Window, format, layout);
      lz4.window.x1 += 1;
      EXPECT_THAT(decodeError(lz4, Codec::kLz4Window, format), HasSubstr("lz4 data decode to"));
      lz4.window.x1 -= 2;
      EXPECT_THAT(decodeError(lz4, Codec::kLz4Window, format), HasSubstr("lz4"));
      EncodedSegment zstd = validSegment(Codec::kZstdWindow, format, layout);
      zstd.window.y1 -= 1;
      EXPECT_THAT(decodeError(zstd, Codec::kZstdWindow, format), HasSubstr("zstd frame declares"));
      // The same pixels read in the other format are the wrong size.
      EXPECT_THAT(decodeError(validSegment(Codec::kZstdWindow, format, layout), Codec::kZstdWindow,
                              format == PixelFormat::kFloat32 ? PixelFormat::kFloat16
                                                              : PixelFormat::kFloat32),
                  HasSubstr("zstd frame declares"));
    }
}

TEST(CodecMalformed, UnknownCodecFormatOrLayout) {
  // Oracle: the enums' values off the network may be anything.
  const EncodedSegment s = validSegment(Codec::kRaw, PixelFormat::kFloat32);
  EXPECT_THAT(decodeError(s, static_cast<Codec>(5), PixelFormat::kFloat32),
              HasSubstr("unknown codec 5"));
  EXPECT_THAT(decodeError(s, Codec::kRaw, static_cast<PixelFormat>(2)),
              HasSubstr("unknown pixel format 2"));
  EncodedSegment badLayout = s;
  badLayout.layout = static_cast<PixelLayout>(2);
  IntermediateImage image(16, 8);
  EXPECT_THAT(errorOf([&] { decodeSegment(badLayout, Codec::kRaw, PixelFormat::kFloat32, image); }),
              HasSubstr("unknown pixel layout 2"));
}

TEST(CodecMalformed, CorruptedSegmentsThrowOrDecodeButStayInTheWindow) {
  // Oracle: the sentinel outside the window. Flipped, dropped and inserted bytes anywhere in
  // valid segments either decode (some corruptions are valid data) or throw sw::Error;
  // nothing else (crash, other exception, write outside the window) is acceptable. Run under
  // the asan preset this also catches out-of-bounds reads.
  std::mt19937 rng(1234);
  for (const PixelLayout layout : kLayouts) {
    const IntermediateImage source = discImage(41, 23, layout);
    const Pixel sentinel = uniformPixel(kSentinel, source.channels());
    const PixelWindow region{3, 2, 38, 20};
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment valid = encodeRegion(source, region, codec, format);
        int thrown = 0;
        for (int trial = 0; trial < 300; ++trial) {
          EncodedSegment s = valid;
          const size_t at = rng() % s.bytes.size();
          switch (trial % 3) {
            case 0:
              s.bytes[at] ^= static_cast<uint8_t>(1u << (rng() % 8));
              break;
            case 1:
              s.bytes.erase(s.bytes.begin() + static_cast<std::ptrdiff_t>(at));
              break;
            default:
              s.bytes.insert(s.bytes.begin() + static_cast<std::ptrdiff_t>(at),
                             static_cast<uint8_t>(rng()));
              break;
          }
          IntermediateImage image = filled(41, 23, kSentinel, layout);
          try {
            decodeSegment(s, codec, format, image);
          } catch (const sw::Error&) {
            ++thrown;
          }
          int outside = 0;
          for (int y = 0; y < 23; ++y)
            for (int x = 0; x < 41; ++x) {
              const PixelWindow& w = s.window;
              if ((x < w.x0 || x >= w.x1 || y < w.y0 || y >= w.y1) &&
                  !sameBits(pixelAt(image, x, y), sentinel))
                ++outside;
            }
          ASSERT_EQ(outside, 0) << nameOf(codec, format, layout) << " trial " << trial;
        }
        // Dropping or inserting a byte always breaks the size, so most corruptions are caught.
        EXPECT_GE(thrown, 200) << nameOf(codec, format, layout);
      }
  }
}

}  // namespace
}  // namespace sw::net
