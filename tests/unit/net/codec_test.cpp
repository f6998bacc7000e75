// Intermediate-image codecs (src/net/codec.h). The oracle for float32 is the source image
// itself, bit for bit (the codecs are lossless); for float16 it is each channel through
// binary16 and back, with the conversion itself checked against exact arithmetic in double
// (every half and every float is a double, so nearest and ties are decided exactly).
// Decoding targets are pre-filled outside the window with a NaN sentinel whose payload no
// codec produces, so a stray write shows.

#include "net/codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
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
using compositor::PixelWindow;
using ::testing::HasSubstr;

const Codec kCodecs[] = {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window,
                         Codec::kZstdWindow};
const PixelFormat kFormats[] = {PixelFormat::kFloat32, PixelFormat::kFloat16};
const float kSentinel = std::bit_cast<float>(0x7fd5a5a5u);  // a quiet NaN

bool windowed(Codec codec) { return codec != Codec::kRaw && codec != Codec::kRleImage; }

bool sameBits(const glm::vec4& a, const glm::vec4& b) { return std::memcmp(&a, &b, 16) == 0; }

bool isZero(const glm::vec4& p) {
  const glm::vec4 zero(0.0f);
  return sameBits(p, zero);
}

std::string text(const glm::vec4& p) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "(%.9g %.9g %.9g %.9g | %08x %08x %08x %08x)",
                static_cast<double>(p.r), static_cast<double>(p.g), static_cast<double>(p.b),
                static_cast<double>(p.a), std::bit_cast<uint32_t>(p.r),
                std::bit_cast<uint32_t>(p.g), std::bit_cast<uint32_t>(p.b),
                std::bit_cast<uint32_t>(p.a));
  return buffer;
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
glm::vec4 expectedPixel(const glm::vec4& p, PixelFormat format) {
  if (format == PixelFormat::kFloat32) return p;
  glm::vec4 q;
  for (int c = 0; c < 4; ++c) q[c] = halfBitsToFloat(floatToHalfBits(p[c]));
  return q;
}

// Brute-force touched window: every pixel of the region not all-bits-zero.
PixelWindow bruteTouchedWindow(const IntermediateImage& image, const PixelWindow& region) {
  PixelWindow w{region.x1, region.y1, region.x0, region.y0};
  bool any = false;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      if (!isZero(image.rgba(x, y))) {
        any = true;
        w = {std::min(w.x0, x), std::min(w.y0, y), std::max(w.x1, x + 1), std::max(w.y1, y + 1)};
      }
  return any ? w : PixelWindow{region.x0, region.y0, region.x0, region.y0};
}

IntermediateImage filled(int width, int height, float value) {
  IntermediateImage image(width, height);
  for (int y = 0; y < height; ++y) std::fill(image.row(y), image.row(y) + width, glm::vec4(value));
  return image;
}

// Encodes `region` and decodes it into a sentinel-filled image; checks the window the codec
// chose, the size bound, every pixel in the window against the oracle, and that nothing
// outside the window was written. Returns the segment for further checks.
EncodedSegment roundTrip(const IntermediateImage& source, const PixelWindow& region, Codec codec,
                         PixelFormat format) {
  SCOPED_TRACE(std::string(codecName(codec)) + " " + pixelFormatName(format) + " region " +
               text(region));
  const EncodedSegment segment = encodeRegion(source, region, codec, format);
  const PixelWindow expectedWindow = windowed(codec) ? bruteTouchedWindow(source, region) : region;
  EXPECT_TRUE(segment.window == expectedWindow)
      << text(segment.window) << " vs " << text(expectedWindow);
  EXPECT_LE(segment.bytes.size(), maxEncodedBytes(codec, format, pixelCount(segment.window)));
  if (segment.window.empty()) {
    EXPECT_TRUE(segment.bytes.empty());
  }

  IntermediateImage decoded = filled(source.width(), source.height(), kSentinel);
  decodeSegment(segment, codec, format, decoded);
  int bad = 0;
  const PixelWindow& w = segment.window;
  for (int y = 0; y < source.height(); ++y)
    for (int x = 0; x < source.width(); ++x) {
      const bool inside = !w.empty() && x >= w.x0 && x < w.x1 && y >= w.y0 && y < w.y1;
      const glm::vec4 want = inside ? expectedPixel(source.rgba(x, y), format) : glm::vec4(kSentinel);
      if (!sameBits(decoded.rgba(x, y), want) && ++bad <= 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << ") " << (inside ? "inside" : "outside")
                      << " the window: " << text(decoded.rgba(x, y)) << ", want " << text(want);
      // The window codecs may leave out only pixels that are zero.
      const bool inRegion = x >= region.x0 && x < region.x1 && y >= region.y0 && y < region.y1;
      if (inRegion && !inside && !isZero(source.rgba(x, y)) && ++bad <= 5)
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
// premultiplied, zero outside; odd width and height catch row-length assumptions.
IntermediateImage discImage(int width, int height) {
  IntermediateImage image(width, height);
  const float cx = 0.45f * static_cast<float>(width), cy = 0.55f * static_cast<float>(height);
  const float radius = 0.4f * static_cast<float>(std::min(width, height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float dx = static_cast<float>(x) + 0.5f - cx, dy = static_cast<float>(y) + 0.5f - cy;
      const float r = std::sqrt(dx * dx + dy * dy) / radius;
      if (r >= 1.0f) continue;
      const float a = 1.0f - r * r * (0.5f + 0.5f * std::sin(0.3f * static_cast<float>(x)));
      image.row(y)[x] =
          glm::vec4(a * 0.8f, a * (0.2f + 0.001f * static_cast<float>(y)), a * 0.4f * r, a);
    }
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

std::string decodeError(const EncodedSegment& segment, Codec codec, PixelFormat format,
                        int width = 16, int height = 8) {
  IntermediateImage image(width, height);
  return errorOf([&] { decodeSegment(segment, codec, format, image); });
}

TEST(Codec, NamesParseBackAndSizes) {
  // Oracle: the names the header lists.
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
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat32), 16u);
  EXPECT_EQ(bytesPerPixel(PixelFormat::kFloat16), 8u);
}

TEST(Codec, EmptyRegionGivesEmptyWindowAndNoBytes) {
  // Oracle: an empty region has no pixels to send.
  const IntermediateImage image = filled(9, 7, 0.5f);
  for (const PixelWindow region :
       {PixelWindow{3, 4, 3, 4}, PixelWindow{0, 0, 9, 0}, PixelWindow{2, 1, 2, 7}}) {
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment s = roundTrip(image, region, codec, format);
        EXPECT_TRUE(s.window.empty());
        EXPECT_TRUE(s.bytes.empty());
      }
  }
  EXPECT_EQ(maxEncodedBytes(Codec::kZstdWindow, PixelFormat::kFloat32, 0), 0u);
}

TEST(Codec, UntouchedRegion) {
  // Oracle: the region holds only zero pixels (the image has colour elsewhere), so the
  // window codecs send nothing while raw and rle-image send the whole region as zeros.
  IntermediateImage image(20, 10);
  image.row(1)[1] = glm::vec4(0.25f);
  image.row(8)[18] = glm::vec4(0.5f);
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
  // A single zero run: varint 55, varint 0.
  const EncodedSegment rle = encodeRegion(image, region, Codec::kRleImage, PixelFormat::kFloat32);
  EXPECT_EQ(rle.bytes, (std::vector<uint8_t>{55, 0}));
}

TEST(Codec, FullImageEveryPixelNonZero) {
  // Oracle: the source; every pixel is opaque, so every window is the whole image.
  IntermediateImage image(33, 17);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) image.row(y)[x] = glm::vec4(u(rng), u(rng), u(rng), 1);
  roundTripAll(image, whole(image));
}

TEST(Codec, OnePixelWindow) {
  // Oracle: one non-zero pixel, in each corner and in the middle: the window is that pixel.
  for (const glm::ivec2 at : {glm::ivec2(0, 0), glm::ivec2(14, 0), glm::ivec2(0, 10),
                              glm::ivec2(14, 10), glm::ivec2(7, 5)}) {
    IntermediateImage image(15, 11);
    image.row(at.y)[at.x] = glm::vec4(0.1f, 0.2f, 0.3f, 0.75f);
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        const EncodedSegment s = roundTrip(image, whole(image), codec, format);
        if (windowed(codec)) {
          EXPECT_EQ(pixelCount(s.window), 1);
        }
      }
  }
}

TEST(Codec, RealisticDiscImage) {
  // Oracle: the source; a 257x131 disc of varying alpha on zero background.
  const IntermediateImage image = discImage(257, 131);
  roundTripAll(image, whole(image));
  // The window codecs send less than the whole image's raw bytes.
  const size_t raw =
      encodeRegion(image, whole(image), Codec::kRaw, PixelFormat::kFloat32).bytes.size();
  EXPECT_EQ(raw, 257u * 131u * 16u);
  for (const Codec codec :
       {Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window, Codec::kZstdWindow})
    EXPECT_LT(encodeRegion(image, whole(image), codec, PixelFormat::kFloat32).bytes.size(), raw)
        << codecName(codec);
}

TEST(Codec, SubRegionsLeaveTheRestAlone) {
  // Oracle: the source inside the window, the sentinel everywhere else (roundTrip checks
  // both); regions cut through the disc, touch its edge, and miss it.
  const IntermediateImage image = discImage(257, 131);
  for (const PixelWindow region :
       {PixelWindow{0, 0, 257, 40}, PixelWindow{0, 40, 257, 41}, PixelWindow{100, 30, 101, 100},
        PixelWindow{60, 50, 200, 90}, PixelWindow{250, 0, 257, 131}, PixelWindow{0, 120, 257, 131},
        PixelWindow{3, 5, 4, 6}})
    roundTripAll(image, region);
}

TEST(Codec, SectionsDecodeIntoOneImage) {
  // Oracle: the whole source image. Ranks encode contiguous row ranges (odd counts catch
  // partition bugs); the display decodes every section into one zeroed image.
  const IntermediateImage image = discImage(101, 77);
  for (const int sections : {1, 2, 3, 4, 7}) {
    for (const Codec codec : kCodecs) {
      IntermediateImage decoded(image.width(), image.height());
      for (int s = 0; s < sections; ++s) {
        const PixelWindow region{0, image.height() * s / sections, image.width(),
                                 image.height() * (s + 1) / sections};
        decodeSegment(encodeRegion(image, region, codec, PixelFormat::kFloat32), codec,
                      PixelFormat::kFloat32, decoded);
      }
      EXPECT_EQ(std::memcmp(decoded.samples().data(), image.samples().data(),
                            image.samples().size() * sizeof(float)),
                0)
          << codecName(codec) << " " << sections << " sections";
    }
  }
}

TEST(Codec, Float32KeepsEveryBit) {
  // Oracle: the source bits. -0.0 alone in a pixel is not a zero pixel (bits differ), and
  // denormals, infinities and NaN payloads must come through untouched.
  IntermediateImage image(6, 3);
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
  int i = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 6; x += 2, i += 4)
      image.row(y)[x] = glm::vec4(values[i % 12], values[(i + 1) % 12], values[(i + 2) % 12],
                                  values[(i + 3) % 12]);
  image.row(1)[5] = glm::vec4(0.0f, -0.0f, 0.0f, 0.0f);
  for (const Codec codec : kCodecs) {
    const EncodedSegment s = roundTrip(image, whole(image), codec, PixelFormat::kFloat32);
    if (windowed(codec)) {
      EXPECT_EQ(s.window.x1, 6) << "the -0.0 pixel is part of the window";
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

TEST(Codec, Float16ZeroPixelsAreExactlyThoseThatRoundToPlusZero) {
  // Oracle: expectedPixel (each channel through binary16). The RLE decides "zero pixel" from
  // the floats; right at the threshold a wrong decision would drop a non-zero half: 2^-25
  // rounds to +0, the next float up to the smallest subnormal, a negative tiny value to -0.
  const uint32_t bits[] = {0x33000000u, 0x33000001u, 0x32ffffffu, 0x80000001u,
                           0x00000001u, 0x337fffffu, 0x33800000u, 0x80000000u};
  IntermediateImage image(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      if ((x + y) % 3 == 0) image.row(y)[x][x % 4] = std::bit_cast<float>(bits[(x + 3 * y) % 8]);
  for (const Codec codec : kCodecs) roundTrip(image, whole(image), codec, PixelFormat::kFloat16);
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
  // come back exactly.
  IntermediateImage image(64, 64);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> logMagnitude(-14.0, std::log2(65504.0));
  std::uniform_int_distribution<int> halfBits(0, 0x7bff);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c)
        image.row(y)[x][c] = y < 32 ? static_cast<float>(std::exp2(logMagnitude(rng))) *
                                          (c == 1 && x % 2 ? -1.0f : 1.0f)
                                    : halfBitsToFloat(static_cast<uint16_t>(halfBits(rng)));
  for (const Codec codec : kCodecs) {
    const EncodedSegment s = encodeRegion(image, whole(image), codec, PixelFormat::kFloat16);
    IntermediateImage decoded(64, 64);
    decodeSegment(s, codec, PixelFormat::kFloat16, decoded);
    double worst = 0.0;
    int inexact = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < 4; ++c) {
          const double want = static_cast<double>(image.rgba(x, y)[c]);
          const double got = static_cast<double>(decoded.rgba(x, y)[c]);
          if (y < 32) {
            worst = std::max(worst, std::fabs(got - want) / std::fabs(want));
          } else if (got != want) {
            ++inexact;
          }
        }
    EXPECT_LE(worst, std::ldexp(1.0, -11)) << codecName(codec);
    EXPECT_GT(worst, std::ldexp(1.0, -13)) << "the values should not all be halves";
    EXPECT_EQ(inexact, 0) << codecName(codec);
  }
}

TEST(Codec, RandomSparseImagesAndRegions) {
  // Oracle: the source (roundTrip). 200 images of random size and density (runs of
  // non-zero pixels, single specks, empty rows), random regions inside them.
  std::mt19937 rng(20240601);
  for (int trial = 0; trial < 200; ++trial) {
    const int width = 1 + static_cast<int>(rng() % 70), height = 1 + static_cast<int>(rng() % 40);
    IntermediateImage image(width, height);
    const double density = std::uniform_real_distribution<double>(0.0, 0.6)(rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (u(rng) < density) {
          const float a = static_cast<float>(u(rng));
          image.row(y)[x] =
              glm::vec4(a * static_cast<float>(u(rng)), 0.0f, a * static_cast<float>(u(rng)), a);
        }
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(width + 1));
    const int y0 = static_cast<int>(rng() % static_cast<unsigned>(height + 1));
    const int x1 = x0 + static_cast<int>(rng() % static_cast<unsigned>(width - x0 + 1));
    const int y1 = y0 + static_cast<int>(rng() % static_cast<unsigned>(height - y0 + 1));
    SCOPED_TRACE("trial " + std::to_string(trial));
    roundTripAll(image, {x0, y0, x1, y1});
    roundTripAll(image, whole(image));
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(Codec, WorstCaseSizesStayWithinTheBound) {
  // Oracle: maxEncodedBytes. Alternating zero and non-zero pixels is RLE's worst case per
  // token; random bits are incompressible for LZ4 and zstd.
  IntermediateImage image(257, 33);
  std::mt19937 rng(5);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if ((x + y) % 2)
        for (int c = 0; c < 4; ++c)
          image.row(y)[x][c] = std::bit_cast<float>(static_cast<uint32_t>(rng()) & 0x3fffffffu);
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats) {
      for (const PixelWindow region : {whole(image), PixelWindow{1, 0, 2, 1},
                                       PixelWindow{0, 0, 2, 1}, PixelWindow{0, 0, 3, 1}}) {
        const EncodedSegment s = encodeRegion(image, region, codec, format);
        EXPECT_LE(s.bytes.size(), maxEncodedBytes(codec, format, pixelCount(s.window)))
            << codecName(codec) << " " << pixelFormatName(format) << " " << text(region);
      }
    }
}

TEST(Codec, ConcurrentEncodersAgreeWithSerial) {
  // Oracle: the bytes of a serial encode. Threads encode sections at the same time, as
  // ranks' threads do; any shared state would show as different bytes (or under TSan).
  const IntermediateImage image = discImage(257, 131);
  for (const Codec codec : kCodecs) {
    std::vector<EncodedSegment> serial(8), parallel(8);
    const auto region = [&](int s) {
      return PixelWindow{0, image.height() * s / 8, image.width(), image.height() * (s + 1) / 8};
    };
    for (int s = 0; s < 8; ++s)
      serial[static_cast<size_t>(s)] = encodeRegion(image, region(s), codec, PixelFormat::kFloat16);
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

TEST(Codec, ReusedSegmentAndScratchMatchFreshCalls) {
  // Oracle: the by-value calls, which start from nothing. One segment and one scratch per
  // side go through large, small, empty and large again (stale bytes beyond a shorter result,
  // or a scratch larger than the window, must not leak into the output).
  const IntermediateImage big = discImage(257, 131);
  const IntermediateImage small = discImage(23, 9);
  const IntermediateImage none(40, 40);
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats) {
      EncodedSegment segment;
      CodecScratch encodeScratch, decodeScratch;
      for (const IntermediateImage* image : {&big, &small, &none, &small, &big}) {
        encodeRegion(*image, whole(*image), codec, format, segment, encodeScratch);
        const EncodedSegment fresh = encodeRegion(*image, whole(*image), codec, format);
        EXPECT_TRUE(segment.window == fresh.window);
        EXPECT_EQ(segment.bytes, fresh.bytes) << codecName(codec) << " " << image->width();
        IntermediateImage reused(image->width(), image->height());
        IntermediateImage once(image->width(), image->height());
        decodeSegment(segment, codec, format, reused, decodeScratch);
        decodeSegment(fresh, codec, format, once);
        EXPECT_EQ(std::memcmp(reused.samples().data(), once.samples().data(),
                              once.samples().size() * sizeof(float)),
                  0);
      }
    }
}

// A valid segment of a 16x8 image with a few touched pixels, for corrupting.
EncodedSegment validSegment(Codec codec, PixelFormat format) {
  IntermediateImage image(16, 8);
  for (int x = 2; x < 14; ++x) image.row(3)[x] = glm::vec4(0.5f, 0.25f, 0.125f, 0.75f);
  image.row(5)[4] = glm::vec4(0.1f, 0.2f, 0.3f, 0.4f);
  return encodeRegion(image, whole(image), codec, format);
}

TEST(CodecMalformed, TruncatedBytes) {
  // Oracle: any strict prefix of a valid segment is missing data, and the message says so.
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats) {
      const EncodedSegment valid = validSegment(codec, format);
      for (const size_t keep :
           {valid.bytes.size() - 1, valid.bytes.size() / 2, size_t{1}, size_t{0}}) {
        EncodedSegment s = valid;
        s.bytes.resize(keep);
        SCOPED_TRACE(std::string(codecName(codec)) + " " + pixelFormatName(format) + " keeping " +
                     std::to_string(keep) + " of " + std::to_string(valid.bytes.size()));
        IntermediateImage image(16, 8);
        EXPECT_THROW(decodeSegment(s, codec, format, image), sw::Error);
        EXPECT_THAT(decodeError(s, codec, format), HasSubstr("truncated"));
      }
    }
}

TEST(CodecMalformed, TrailingBytes) {
  // Oracle: a valid segment with one or more bytes appended has bytes left over.
  for (const Codec codec : kCodecs)
    for (const PixelFormat format : kFormats)
      for (const std::vector<uint8_t>& extra :
           {std::vector<uint8_t>{0}, std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
        EncodedSegment s = validSegment(codec, format);
        s.bytes.insert(s.bytes.end(), extra.begin(), extra.end());
        SCOPED_TRACE(std::string(codecName(codec)) + " " + pixelFormatName(format));
        EXPECT_THAT(decodeError(s, codec, format), HasSubstr("trailing"));
      }
  EncodedSegment empty{{3, 3, 3, 5}, {0}};
  EXPECT_THAT(decodeError(empty, Codec::kLz4Window, PixelFormat::kFloat32), HasSubstr("trailing"));
}

TEST(CodecMalformed, RleRunsPastTheWindow) {
  // Oracle: the window has 4 pixels; runs that claim more go past its end.
  const PixelWindow w{0, 0, 2, 2};
  for (const Codec codec : {Codec::kRleImage, Codec::kRleWindow}) {
    EXPECT_THAT(decodeError({w, {5, 0}}, codec, PixelFormat::kFloat32),
                HasSubstr("zero run at offset 0 runs past the end"));
    EXPECT_THAT(decodeError({w, {0, 5}}, codec, PixelFormat::kFloat32),
                HasSubstr("literal run at offset 1 runs past the end"));
    EXPECT_THAT(decodeError({w, {3, 2}}, codec, PixelFormat::kFloat16),
                HasSubstr("literal run at offset 1 runs past the end"));
    // A run too long only once several tokens are added up.
    std::vector<uint8_t> tokens = {1, 1};
    tokens.insert(tokens.end(), 8, 0x11);
    tokens.insert(tokens.end(), {1, 2});
    EXPECT_THAT(decodeError({w, tokens}, codec, PixelFormat::kFloat16),
                HasSubstr("literal run at offset 11 runs past the end"));
    EXPECT_THAT(decodeError({w, {4, 0, 1, 0}}, codec, PixelFormat::kFloat32),
                HasSubstr("2 trailing bytes"));
    EXPECT_THAT(decodeError({w, {0, 0, 4, 0}}, codec, PixelFormat::kFloat32),
                HasSubstr("covers no pixel"));
    // Huge varints are rejected by value before any allocation or copy.
    EXPECT_THAT(decodeError({w, {0xff, 0xff, 0xff, 0xff, 0x0f, 0}}, codec, PixelFormat::kFloat32),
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
    for (const Codec codec : kCodecs)
      for (const PixelFormat format : kFormats) {
        IntermediateImage image(16, 8);
        EXPECT_THROW(decodeSegment({c.window, bytes}, codec, format, image), sw::Error);
        EXPECT_THAT(decodeError({c.window, bytes}, codec, format), HasSubstr(c.message))
            << codecName(codec) << " " << text(c.window);
      }
}

TEST(CodecMalformed, CompressedGarbageAndWrongSizes) {
  // Oracle: random bytes are not a valid LZ4 block or zstd frame; a valid block decodes to
  // the size it was made from, which is not another window's size.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<uint8_t> garbage(1 + rng() % 200);
    for (uint8_t& b : garbage) b = static_cast<uint8_t>(rng());
    EXPECT_THAT(decodeError({{0, 0, 16, 8}, garbage}, Codec::kLz4Window, PixelFormat::kFloat32),
                HasSubstr("lz4"));
    EXPECT_THAT(decodeError({{0, 0, 16, 8}, garbage}, Codec::kZstdWindow, PixelFormat::kFloat32),
                HasSubstr("zstd"));
  }
  for (const PixelFormat format : kFormats) {
    EncodedSegment lz4 = validSegment(Codec::kLz4Window, format);
    lz4.window.x1 += 1;
    EXPECT_THAT(decodeError(lz4, Codec::kLz4Window, format), HasSubstr("lz4 data decode to"));
    lz4.window.x1 -= 2;
    EXPECT_THAT(decodeError(lz4, Codec::kLz4Window, format), HasSubstr("lz4"));
    EncodedSegment zstd = validSegment(Codec::kZstdWindow, format);
    zstd.window.y1 -= 1;
    EXPECT_THAT(decodeError(zstd, Codec::kZstdWindow, format), HasSubstr("zstd frame declares"));
    // The same pixels read in the other format are the wrong size.
    EXPECT_THAT(decodeError(validSegment(Codec::kZstdWindow, format), Codec::kZstdWindow,
                            format == PixelFormat::kFloat32 ? PixelFormat::kFloat16
                                                            : PixelFormat::kFloat32),
                HasSubstr("zstd frame declares"));
  }
}

TEST(CodecMalformed, UnknownCodecOrFormat) {
  // Oracle: the enums' values off the network may be anything.
  const EncodedSegment s = validSegment(Codec::kRaw, PixelFormat::kFloat32);
  EXPECT_THAT(decodeError(s, static_cast<Codec>(5), PixelFormat::kFloat32),
              HasSubstr("unknown codec 5"));
  EXPECT_THAT(decodeError(s, Codec::kRaw, static_cast<PixelFormat>(2)),
              HasSubstr("unknown pixel format 2"));
}

TEST(CodecMalformed, CorruptedSegmentsThrowOrDecodeButStayInTheWindow) {
  // Oracle: the sentinel outside the window. Flipped, dropped and inserted bytes anywhere in
  // valid segments either decode (some corruptions are valid data) or throw sw::Error;
  // nothing else (crash, other exception, write outside the window) is acceptable. Run under
  // the asan preset this also catches out-of-bounds reads.
  std::mt19937 rng(1234);
  const IntermediateImage source = discImage(41, 23);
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
        IntermediateImage image = filled(41, 23, kSentinel);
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
                !sameBits(image.rgba(x, y), glm::vec4(kSentinel)))
              ++outside;
          }
        ASSERT_EQ(outside, 0) << codecName(codec) << " trial " << trial;
      }
      // Dropping or inserting a byte always breaks the size, so most corruptions are caught.
      EXPECT_GE(thrown, 200) << codecName(codec) << " " << pixelFormatName(format);
    }
}

}  // namespace
}  // namespace sw::net
