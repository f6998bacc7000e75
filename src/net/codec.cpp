#include "net/codec.h"

#include <lz4.h>
#include <zstd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "core/check.h"
#include "core/error.h"
#include "core/little_endian.h"
#include "net/half_float.h"

namespace sw::net {
namespace {

using compositor::IntermediateImage;
using compositor::PixelLayout;
using compositor::PixelWindow;

constexpr size_t kMaxVarintBytes = 10;  // ceil(64 / 7)
constexpr int kZstdLevel = 1;
// 2^-25, half the smallest half subnormal: a float whose bits are at most this (so not
// negative: the sign bit would make them larger) rounds to +0 in binary16, 2^-25 itself being a
// tie that goes to the even 0.
constexpr uint32_t kLargestFloatToHalfZero = 0x33000000u;

bool isValid(Codec codec) { return static_cast<uint8_t>(codec) <= 4; }
bool isValid(PixelFormat format) { return static_cast<uint8_t>(format) <= 1; }
bool isValid(PixelLayout layout) { return static_cast<uint8_t>(layout) <= 1; }

int64_t pixelCount(const PixelWindow& w) {
  if (w.empty()) return 0;
  return static_cast<int64_t>(w.x1 - w.x0) * static_cast<int64_t>(w.y1 - w.y0);
}

std::string windowText(const PixelWindow& w) {
  return "[" + std::to_string(w.x0) + "," + std::to_string(w.x1) + ")x[" + std::to_string(w.y0) +
         "," + std::to_string(w.y1) + ")";
}

// E: bytes of one number (one channel of one pixel) on the wire.
constexpr size_t bytesPerNumber(PixelFormat format) {
  return format == PixelFormat::kFloat16 ? 2 : 4;
}

// The float's bits, never its value: copies through bit_cast keep NaN payloads and -0.0.
uint32_t bitsOf(float value) { return std::bit_cast<uint32_t>(value); }

// The wire form of one number as an integer whose byte k (k = 0 least significant) is the
// number's byte k on the wire; the plane gather and scatter below work on these directly.
template <PixelFormat kFormat>
uint32_t wireBitsOf(float value) {
  if constexpr (kFormat == PixelFormat::kFloat32) {
    return bitsOf(value);
  } else {
    return floatToHalfBits(value);
  }
}
template <PixelFormat kFormat>
float numberFromWireBits(uint32_t bits) {
  if constexpr (kFormat == PixelFormat::kFloat32) {
    return std::bit_cast<float>(bits);
  } else {
    return halfBitsToFloat(static_cast<uint16_t>(bits));
  }
}

// Wire bytes of `count` consecutive numbers (pixels x channels: the layout does not matter
// to a contiguous run); on a little-endian host float32 is a plain copy.
void storeNumbers(const float* numbers, size_t count, PixelFormat format, uint8_t* out) {
  if (kLittleEndianHost && format == PixelFormat::kFloat32) {
    std::memcpy(out, numbers, count * sizeof(float));
    return;
  }
  if (format == PixelFormat::kFloat32) {
    for (size_t i = 0; i < count; ++i) storeLittleEndian<uint32_t>(bitsOf(numbers[i]), out + 4 * i);
  } else {
    for (size_t i = 0; i < count; ++i)
      storeLittleEndian<uint16_t>(floatToHalfBits(numbers[i]), out + 2 * i);
  }
}

void loadNumbers(const uint8_t* in, size_t count, PixelFormat format, float* numbers) {
  if (kLittleEndianHost && format == PixelFormat::kFloat32) {
    std::memcpy(numbers, in, count * sizeof(float));
    return;
  }
  if (format == PixelFormat::kFloat32) {
    for (size_t i = 0; i < count; ++i)
      numbers[i] = std::bit_cast<float>(loadLittleEndian<uint32_t>(in + 4 * i));
  } else {
    for (size_t i = 0; i < count; ++i)
      numbers[i] = halfBitsToFloat(loadLittleEndian<uint16_t>(in + 2 * i));
  }
}

// Runs f(std::integral_constant<int, C>{}) for the image's channel count C, so that the
// per-pixel zero tests below are compiled for 2 and for 4 channels, with no branch on the
// layout inside their loops.
template <class F>
decltype(auto) withChannels(int channels, F&& f) {
  if (channels == 2) return f(std::integral_constant<int, 2>{});
  SW_CHECK_EQ(channels, 4);
  return f(std::integral_constant<int, 4>{});
}

// All kChannels floats of the pixel at `p` bitwise zero: the pixels a touched window may
// leave out.
template <int kChannels>
bool isZeroFloat32(const float* p) {
  uint32_t bits = 0;
  for (int c = 0; c < kChannels; ++c) bits |= bitsOf(p[c]);
  return bits == 0;
}

// Whether the pixel's wire bytes in `format` are all zero (an RLE zero pixel), decided from
// the floats without converting them.
template <int kChannels>
bool isZeroOnWire(const float* p, PixelFormat format) {
  if (format == PixelFormat::kFloat32) return isZeroFloat32<kChannels>(p);
  uint32_t largest = 0;
  for (int c = 0; c < kChannels; ++c) largest = std::max(largest, bitsOf(p[c]));
  return largest <= kLargestFloatToHalfZero;
}

template <int kChannels>
PixelWindow touchedWindowOf(const IntermediateImage& image, const PixelWindow& region) {
  constexpr size_t C = kChannels;
  PixelWindow w{region.x1, region.y1, region.x0, region.y0};
  for (int y = region.y0; y < region.y1; ++y) {
    const float* row = image.rowData(y);
    const auto zero = [&](int x) {
      return isZeroFloat32<kChannels>(row + C * static_cast<size_t>(x));
    };
    int first = region.x0;
    while (first < region.x1 && zero(first)) ++first;
    if (first == region.x1) continue;
    int last = region.x1 - 1;
    while (zero(last)) --last;
    w.x0 = std::min(w.x0, first);
    w.x1 = std::max(w.x1, last + 1);
    w.y0 = std::min(w.y0, y);
    w.y1 = y + 1;
  }
  if (w.empty()) return {region.x0, region.y0, region.x0, region.y0};
  return w;
}

// Calls f(first float of the span, pixel count) for the pixels [start, start + count) of `w`
// in row-major order, one call per row they span. Img is IntermediateImage or const
// IntermediateImage.
template <class Img, class F>
void forEachSpan(Img& image, const PixelWindow& w, int64_t start, int64_t count, F&& f) {
  const size_t channels = static_cast<size_t>(image.channels());
  const int64_t width = w.x1 - w.x0;
  int64_t y = start / width, x = start % width;
  while (count > 0) {
    const int64_t n = std::min(count, width - x);
    f(image.rowData(static_cast<int>(w.y0 + y)) + static_cast<size_t>(w.x0 + x) * channels,
      static_cast<size_t>(n));
    count -= n;
    x = 0;
    ++y;
  }
}

// How many pixels from `start` on have isZeroOnWire == zero, at most up to the window's end.
template <int kChannels>
int64_t runLength(const IntermediateImage& image, const PixelWindow& w, int64_t start, bool zero,
                  PixelFormat format) {
  constexpr size_t C = kChannels;
  const int64_t width = w.x1 - w.x0, height = w.y1 - w.y0;
  int64_t y = start / width, x = start % width, count = 0;
  for (; y < height; ++y, x = 0) {
    const float* row = image.rowData(static_cast<int>(w.y0 + y)) + C * static_cast<size_t>(w.x0);
    for (; x < width; ++x) {
      if (isZeroOnWire<kChannels>(row + C * static_cast<size_t>(x), format) != zero) return count;
      ++count;
    }
  }
  return count;
}

void appendVarint(std::vector<uint8_t>& out, uint64_t value) {
  while (value >= 0x80u) {
    out.push_back(static_cast<uint8_t>(value | 0x80u));
    value >>= 7;
  }
  out.push_back(static_cast<uint8_t>(value));
}

// Resizes a buffer that is reused from frame to frame. A fresh buffer gets exactly `size`; one
// in use that must grow reserves a quarter more (at most `cap`): the intermediate image grows
// a little with every view of a rotation, and growing to the exact size would reallocate (and
// page-fault in a fresh block) on every frame.
void resizeReused(std::vector<uint8_t>& v, size_t size,
                  size_t cap = std::numeric_limits<size_t>::max()) {
  if (v.capacity() < size)
    v.reserve(v.capacity() == 0 ? size : std::max(size, std::min(cap, size + size / 4)));
  v.resize(size);
}

// Makes `v` hold at least `size` bytes; it only grows, so a reused scratch is zeroed once.
uint8_t* atLeast(std::vector<uint8_t>& v, size_t size,
                 size_t cap = std::numeric_limits<size_t>::max()) {
  if (v.size() < size) resizeReused(v, size, cap);
  return v.data();
}

// The window's pixel bytes in the image's layout and `format`.
size_t windowBytes(const PixelWindow& w, PixelFormat format, const IntermediateImage& image) {
  return static_cast<size_t>(pixelCount(w)) * bytesPerPixel(format, image.layout());
}

// A decoder's bound on scratch growth: the image's pixels in the format (the caller's
// allocation), so nothing from the network can make a decoder allocate more.
size_t imageBytes(const IntermediateImage& image, PixelFormat format) {
  return static_cast<size_t>(image.width()) * static_cast<size_t>(image.height()) *
         bytesPerPixel(format, image.layout());
}

void encodeRaw(const IntermediateImage& image, const PixelWindow& w, PixelFormat format,
               std::vector<uint8_t>& out) {
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t rowNumbers = static_cast<size_t>(w.x1 - w.x0) * channels;
  const size_t rowBytes = rowNumbers * bytesPerNumber(format);
  resizeReused(out, windowBytes(w, format, image));
  for (int y = w.y0; y < w.y1; ++y)
    storeNumbers(image.rowData(y) + static_cast<size_t>(w.x0) * channels, rowNumbers, format,
                 out.data() + static_cast<size_t>(y - w.y0) * rowBytes);
}

template <int kChannels>
void encodeRle(const IntermediateImage& image, const PixelWindow& w, PixelFormat format,
               std::vector<uint8_t>& out) {
  const int64_t n = pixelCount(w);
  const size_t bpp = bytesPerPixel(format, image.layout());
  out.clear();
  for (int64_t i = 0; i < n;) {
    const int64_t zeros = runLength<kChannels>(image, w, i, true, format);
    const int64_t literals =
        i + zeros < n ? runLength<kChannels>(image, w, i + zeros, false, format) : 0;
    appendVarint(out, static_cast<uint64_t>(zeros));
    appendVarint(out, static_cast<uint64_t>(literals));
    size_t at = out.size();
    out.resize(at + static_cast<size_t>(literals) * bpp);
    forEachSpan(image, w, i + zeros, literals, [&](const float* pixels, size_t count) {
      storeNumbers(pixels, count * kChannels, format, out.data() + at);
      at += count * bpp;
    });
    i += zeros + literals;
  }
}

// Byte planes (see codec.h). The pixel bytes are CN numbers of kBytes bytes each (4 for
// float32, 2 for float16), number q = Cp + c being channel c of pixel p; plane k holds byte k
// of every number, so byte k of number q sits at k * CN + q. A row of the window is CW
// consecutive numbers in the image and CW consecutive bytes in each plane, so the loops walk
// the row's floats in order whatever C is, writing consecutive bytes into each plane, which
// keeps the gather about as fast as a copy.
template <PixelFormat kFormat>
void gatherPlanesOf(const IntermediateImage& image, const PixelWindow& w, uint8_t* planes) {
  constexpr size_t kBytes = bytesPerNumber(kFormat);
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t numbers = channels * static_cast<size_t>(pixelCount(w));
  const size_t rowNumbers = channels * static_cast<size_t>(w.x1 - w.x0);
  uint8_t* at = planes;
  for (int y = w.y0; y < w.y1; ++y) {
    const float* row = image.rowData(y) + channels * static_cast<size_t>(w.x0);
    for (size_t i = 0; i < rowNumbers; ++i) {
      const uint32_t bits = wireBitsOf<kFormat>(row[i]);
      for (size_t k = 0; k < kBytes; ++k)
        at[k * numbers + i] = static_cast<uint8_t>(bits >> (8 * k));
    }
    at += rowNumbers;
  }
}

template <PixelFormat kFormat>
void scatterPlanesOf(const uint8_t* planes, const PixelWindow& w, IntermediateImage& image) {
  constexpr size_t kBytes = bytesPerNumber(kFormat);
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t numbers = channels * static_cast<size_t>(pixelCount(w));
  const size_t rowNumbers = channels * static_cast<size_t>(w.x1 - w.x0);
  const uint8_t* at = planes;
  for (int y = w.y0; y < w.y1; ++y) {
    float* row = image.rowData(y) + channels * static_cast<size_t>(w.x0);
    for (size_t i = 0; i < rowNumbers; ++i) {
      uint32_t bits = 0;
      for (size_t k = 0; k < kBytes; ++k) bits |= uint32_t{at[k * numbers + i]} << (8 * k);
      row[i] = numberFromWireBits<kFormat>(bits);
    }
    at += rowNumbers;
  }
}

// The window's pixel bytes as byte planes, in `scratch`.
const uint8_t* gatherPlanes(const IntermediateImage& image, const PixelWindow& w,
                            PixelFormat format, std::vector<uint8_t>& scratch) {
  uint8_t* planes = atLeast(scratch, windowBytes(w, format, image));
  if (format == PixelFormat::kFloat32) {
    gatherPlanesOf<PixelFormat::kFloat32>(image, w, planes);
  } else {
    gatherPlanesOf<PixelFormat::kFloat16>(image, w, planes);
  }
  return planes;
}

void scatterPlanes(const uint8_t* planes, const PixelWindow& w, PixelFormat format,
                   IntermediateImage& image) {
  if (format == PixelFormat::kFloat32) {
    scatterPlanesOf<PixelFormat::kFloat32>(planes, w, image);
  } else {
    scatterPlanesOf<PixelFormat::kFloat16>(planes, w, image);
  }
}

void encodeLz4(const IntermediateImage& image, const PixelWindow& w, PixelFormat format,
               std::vector<uint8_t>& out, CodecScratch& scratch) {
  const size_t size = windowBytes(w, format, image);
  if (size > static_cast<size_t>(LZ4_MAX_INPUT_SIZE))
    fail("lz4-window encode", "window " + windowText(w) + " has " + std::to_string(size) +
                                  " bytes, more than LZ4's limit of " +
                                  std::to_string(LZ4_MAX_INPUT_SIZE) +
                                  " (use zstd-window or smaller sections)");
  const uint8_t* planes = gatherPlanes(image, w, format, scratch.planes);
  const int bound = LZ4_compressBound(static_cast<int>(size));
  resizeReused(out, static_cast<size_t>(bound));
  const int written =
      LZ4_compress_default(reinterpret_cast<const char*>(planes),
                           reinterpret_cast<char*>(out.data()), static_cast<int>(size), bound);
  // With a destination of LZ4_compressBound bytes compression cannot fail.
  SW_CHECK(written > 0);
  out.resize(static_cast<size_t>(written));
}

void encodeZstd(const IntermediateImage& image, const PixelWindow& w, PixelFormat format,
                std::vector<uint8_t>& out, CodecScratch& scratch) {
  const size_t size = windowBytes(w, format, image);
  const uint8_t* planes = gatherPlanes(image, w, format, scratch.planes);
  const size_t bound = ZSTD_compressBound(size);
  resizeReused(out, bound);
  const size_t written = ZSTD_compress(out.data(), bound, planes, size, kZstdLevel);
  // Only an allocation failure inside zstd can get here; that is not the peer's fault either.
  if (ZSTD_isError(written))
    fail("zstd-window encode", std::string("ZSTD_compress: ") + ZSTD_getErrorName(written));
  out.resize(written);
}

// Reads from bytes[pos, size); every failure names the segment (`where`).
class ByteReader {
 public:
  ByteReader(const std::vector<uint8_t>& bytes, const std::string& where)
      : mBytes(bytes), mWhere(where) {}
  size_t left() const { return mBytes.size() - mPos; }
  size_t position() const { return mPos; }
  const uint8_t* take(size_t count, const char* what) {
    if (count > left())
      fail(mWhere, "truncated at offset " + std::to_string(mPos) + ": " + what + " (" +
                       std::to_string(count) + " bytes), only " + std::to_string(left()) + " left");
    const uint8_t* p = mBytes.data() + mPos;
    mPos += count;
    return p;
  }
  // An unsigned LEB128 varint of at most 10 bytes whose value is at most `limit`.
  uint64_t varint(uint64_t limit, const char* what) {
    const size_t start = mPos;
    uint64_t value = 0;
    for (size_t i = 0;; ++i) {
      if (i == kMaxVarintBytes)
        fail(mWhere, std::string("varint for the ") + what + " at offset " + std::to_string(start) +
                         " is longer than 10 bytes");
      const uint8_t byte = *take(1, "a varint byte");
      const uint64_t group = byte & 0x7fu;
      // The tenth byte holds bit 63 alone; anything above would overflow 64 bits.
      if (i == kMaxVarintBytes - 1 && group > 1)
        fail(mWhere, std::string("varint for the ") + what + " at offset " + std::to_string(start) +
                         " overflows 64 bits");
      value |= group << (7 * i);
      if (value > limit)
        fail(mWhere, std::string("the ") + what + " at offset " + std::to_string(start) +
                         " runs past the end of the window (" + std::to_string(limit) +
                         " pixels left)");
      if ((byte & 0x80u) == 0) return value;
    }
  }

 private:
  const std::vector<uint8_t>& mBytes;
  const std::string& mWhere;
  size_t mPos = 0;
};

void checkExactSize(const EncodedSegment& segment, size_t expected, const std::string& where) {
  if (segment.bytes.size() < expected)
    fail(where, "truncated: " + std::to_string(segment.bytes.size()) + " bytes for " +
                    std::to_string(expected) + " bytes of pixels");
  if (segment.bytes.size() > expected)
    fail(where, std::to_string(segment.bytes.size() - expected) +
                    " trailing bytes after the window's " + std::to_string(expected) +
                    " bytes of pixels");
}

void decodeRaw(const EncodedSegment& segment, PixelFormat format, IntermediateImage& image,
               const std::string& where) {
  const PixelWindow& w = segment.window;
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t rowNumbers = static_cast<size_t>(w.x1 - w.x0) * channels;
  const size_t rowBytes = rowNumbers * bytesPerNumber(format);
  checkExactSize(segment, windowBytes(w, format, image), where);
  for (int y = w.y0; y < w.y1; ++y)
    loadNumbers(segment.bytes.data() + static_cast<size_t>(y - w.y0) * rowBytes, rowNumbers, format,
                image.rowData(y) + static_cast<size_t>(w.x0) * channels);
}

void decodeRle(const EncodedSegment& segment, PixelFormat format, IntermediateImage& image,
               const std::string& where) {
  const PixelWindow& w = segment.window;
  const int64_t n = pixelCount(w);
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t bpp = bytesPerPixel(format, image.layout());
  ByteReader in(segment.bytes, where);
  for (int64_t i = 0; i < n;) {
    const size_t tokenAt = in.position();
    const uint64_t zeros = in.varint(static_cast<uint64_t>(n - i), "zero run");
    const uint64_t literals = in.varint(static_cast<uint64_t>(n - i) - zeros, "literal run");
    if (zeros + literals == 0)
      fail(where, "RLE token at offset " + std::to_string(tokenAt) + " covers no pixel");
    const int64_t z = static_cast<int64_t>(zeros), l = static_cast<int64_t>(literals);
    const uint8_t* data = in.take(static_cast<size_t>(l) * bpp, "the literal pixels");
    forEachSpan(image, w, i, z, [&](float* pixels, size_t count) {
      std::fill(pixels, pixels + count * channels, 0.0f);
    });
    forEachSpan(image, w, i + z, l, [&](float* pixels, size_t count) {
      loadNumbers(data, count * channels, format, pixels);
      data += count * bpp;
    });
    i += z + l;
  }
  if (in.left() > 0)
    fail(where, std::to_string(in.left()) + " trailing bytes after the last RLE token");
}

void decodeLz4(const EncodedSegment& segment, PixelFormat format, IntermediateImage& image,
               CodecScratch& scratch, const std::string& where) {
  const size_t expected = windowBytes(segment.window, format, image);
  const size_t size = segment.bytes.size();
  // LZ4 blocks have no header; the smallest block (one token, no literals) is one byte.
  if (size == 0) fail(where, "truncated: no lz4 data for " + std::to_string(expected) + " bytes");
  if (expected > static_cast<size_t>(LZ4_MAX_INPUT_SIZE) ||
      size > static_cast<size_t>(std::numeric_limits<int>::max()))
    fail(where, "lz4 block of " + std::to_string(size) + " bytes for " + std::to_string(expected) +
                    " bytes of pixels exceeds LZ4's 32-bit sizes");
  uint8_t* planes = atLeast(scratch.planes, expected, imageBytes(image, format));
  const int decoded = LZ4_decompress_safe(reinterpret_cast<const char*>(segment.bytes.data()),
                                          reinterpret_cast<char*>(planes), static_cast<int>(size),
                                          static_cast<int>(expected));
  if (decoded < 0)
    fail(where, "corrupt lz4 data (truncated, trailing bytes, or more than the window's " +
                    std::to_string(expected) + " bytes): LZ4_decompress_safe returned " +
                    std::to_string(decoded));
  if (static_cast<size_t>(decoded) != expected)
    fail(where, "lz4 data decode to " + std::to_string(decoded) + " bytes, the window needs " +
                    std::to_string(expected) + " (truncated, or made for another window)");
  scatterPlanes(planes, segment.window, format, image);
}

void decodeZstd(const EncodedSegment& segment, PixelFormat format, IntermediateImage& image,
                CodecScratch& scratch, const std::string& where) {
  const size_t expected = windowBytes(segment.window, format, image);
  const uint8_t* src = segment.bytes.data();
  const size_t size = segment.bytes.size();
  const unsigned long long declared = ZSTD_getFrameContentSize(src, size);
  if (declared == ZSTD_CONTENTSIZE_ERROR)
    fail(where, "not a zstd frame (bad magic number or truncated header, " + std::to_string(size) +
                    " bytes)");
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != expected)
    fail(where, "zstd frame declares " + std::to_string(declared) + " bytes, the window needs " +
                    std::to_string(expected));
  const size_t frame = ZSTD_findFrameCompressedSize(src, size);
  if (ZSTD_isError(frame))
    fail(where, std::string("truncated or corrupt zstd frame: ") + ZSTD_getErrorName(frame));
  if (frame != size)
    fail(where, std::to_string(size - frame) + " trailing bytes after the zstd frame");
  uint8_t* planes = atLeast(scratch.planes, expected, imageBytes(image, format));
  const size_t decoded = ZSTD_decompress(planes, expected, src, size);
  if (ZSTD_isError(decoded))
    fail(where, std::string("corrupt zstd data: ") + ZSTD_getErrorName(decoded));
  if (decoded != expected)
    fail(where, "zstd data decode to " + std::to_string(decoded) + " bytes, the window needs " +
                    std::to_string(expected));
  scatterPlanes(planes, segment.window, format, image);
}

}  // namespace

const char* codecName(Codec codec) {
  switch (codec) {
    case Codec::kRaw:
      return "raw";
    case Codec::kRleImage:
      return "rle-image";
    case Codec::kRleWindow:
      return "rle-window";
    case Codec::kLz4Window:
      return "lz4-window";
    case Codec::kZstdWindow:
      return "zstd-window";
  }
  return "unknown";
}

std::optional<Codec> parseCodec(std::string_view name) {
  for (const Codec c :
       {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window, Codec::kZstdWindow})
    if (name == codecName(c)) return c;
  return std::nullopt;
}

const char* pixelFormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kFloat32:
      return "float32";
    case PixelFormat::kFloat16:
      return "float16";
  }
  return "unknown";
}

std::optional<PixelFormat> parsePixelFormat(std::string_view name) {
  for (const PixelFormat f : {PixelFormat::kFloat32, PixelFormat::kFloat16})
    if (name == pixelFormatName(f)) return f;
  return std::nullopt;
}

size_t bytesPerPixel(PixelFormat format, PixelLayout layout) {
  return static_cast<size_t>(compositor::channelsOf(layout)) * bytesPerNumber(format);
}

EncodedSegment encodeRegion(const IntermediateImage& image, const PixelWindow& region, Codec codec,
                            PixelFormat format) {
  EncodedSegment segment;
  CodecScratch scratch;
  encodeRegion(image, region, codec, format, segment, scratch);
  return segment;
}

void decodeSegment(const EncodedSegment& segment, Codec codec, PixelFormat format,
                   IntermediateImage& image) {
  CodecScratch scratch;
  decodeSegment(segment, codec, format, image, scratch);
}

void encodeRegion(const IntermediateImage& image, const PixelWindow& region, Codec codec,
                  PixelFormat format, EncodedSegment& segment, CodecScratch& scratch) {
  SW_CHECK(0 <= region.x0 && region.x0 <= region.x1 && region.x1 <= image.width());
  SW_CHECK(0 <= region.y0 && region.y0 <= region.y1 && region.y1 <= image.height());
  if (!isValid(codec))
    fail("encodeRegion", "unknown codec " + std::to_string(static_cast<int>(codec)));
  if (!isValid(format))
    fail("encodeRegion", "unknown pixel format " + std::to_string(static_cast<int>(format)));
  const int channels = image.channels();
  const bool windowed = codec != Codec::kRaw && codec != Codec::kRleImage;
  segment.layout = image.layout();
  segment.window =
      windowed
          ? withChannels(channels, [&](auto c) { return touchedWindowOf<c.value>(image, region); })
          : region;
  // The bytes are resized, not cleared, so that a reused vector is not zeroed again in full.
  if (segment.window.empty()) {
    segment.bytes.clear();
    return;
  }
  switch (codec) {
    case Codec::kRaw:
      encodeRaw(image, segment.window, format, segment.bytes);
      break;
    case Codec::kRleImage:
    case Codec::kRleWindow:
      withChannels(channels, [&](auto c) {
        encodeRle<c.value>(image, segment.window, format, segment.bytes);
      });
      break;
    case Codec::kLz4Window:
      encodeLz4(image, segment.window, format, segment.bytes, scratch);
      break;
    case Codec::kZstdWindow:
      encodeZstd(image, segment.window, format, segment.bytes, scratch);
      break;
  }
}

void decodeSegment(const EncodedSegment& segment, Codec codec, PixelFormat format,
                   IntermediateImage& image, CodecScratch& scratch) {
  const PixelWindow& w = segment.window;
  const std::string where = std::string(codecName(codec)) + " " + pixelFormatName(format) + " " +
                            compositor::pixelLayoutName(segment.layout) + " segment " +
                            windowText(w);
  if (!isValid(codec)) fail(where, "unknown codec " + std::to_string(static_cast<int>(codec)));
  if (!isValid(format))
    fail(where, "unknown pixel format " + std::to_string(static_cast<int>(format)));
  if (!isValid(segment.layout))
    fail(where, "unknown pixel layout " + std::to_string(static_cast<int>(segment.layout)));
  // The bytes alone cannot tell the layouts apart (an RLE stream of either may parse as the
  // other), so a mismatch is refused before anything is read or written.
  if (image.layout() != segment.layout)
    fail(where, std::string("the image to decode into is ") +
                    compositor::pixelLayoutName(image.layout()) +
                    " (size it with the reply's layout)");
  if (w.x0 < 0 || w.y0 < 0) fail(where, "window has a negative corner");
  if (w.x1 < w.x0) fail(where, "window has x1 < x0");
  if (w.y1 < w.y0) fail(where, "window has y1 < y0");
  if (w.x1 > image.width() || w.y1 > image.height())
    fail(where, "window lies outside the " + std::to_string(image.width()) + "x" +
                    std::to_string(image.height()) + " image");
  if (w.empty()) {
    if (!segment.bytes.empty())
      fail(where, std::to_string(segment.bytes.size()) + " trailing bytes for an empty window");
    return;
  }
  switch (codec) {
    case Codec::kRaw:
      decodeRaw(segment, format, image, where);
      break;
    case Codec::kRleImage:
    case Codec::kRleWindow:
      decodeRle(segment, format, image, where);
      break;
    case Codec::kLz4Window:
      decodeLz4(segment, format, image, scratch, where);
      break;
    case Codec::kZstdWindow:
      decodeZstd(segment, format, image, scratch, where);
      break;
  }
}

size_t maxEncodedBytes(Codec codec, PixelFormat format, PixelLayout layout, int64_t pixels) {
  SW_CHECK_GE(pixels, 0);
  // Far beyond any image (2^31 x 2^31 pixels would be 2^62); keeps the sums below in range.
  SW_CHECK_LE(pixels, int64_t{1} << 56);
  if (!isValid(codec))
    fail("maxEncodedBytes", "unknown codec " + std::to_string(static_cast<int>(codec)));
  if (!isValid(format))
    fail("maxEncodedBytes", "unknown pixel format " + std::to_string(static_cast<int>(format)));
  if (!isValid(layout))
    fail("maxEncodedBytes", "unknown pixel layout " + std::to_string(static_cast<int>(layout)));
  if (pixels == 0) return 0;
  const size_t n = static_cast<size_t>(pixels);
  const size_t raw = n * bytesPerPixel(format, layout);
  switch (codec) {
    case Codec::kRaw:
      return raw;
    case Codec::kRleImage:
    case Codec::kRleWindow:
      // T tokens cover the pixels; all but the first and last cover >= 2 (greedy runs), so
      // T <= (n + 2) / 2. A varint of v takes <= 1 + v / 128 bytes and the runs sum to n, so
      // the varints take <= 2T + n / 128 <= n + 2 + n / 128; literals take <= raw.
      return raw + n + n / 128 + 2;
    case Codec::kLz4Window:
      return raw + raw / 255 + 16;  // LZ4_COMPRESSBOUND without its int limit
    case Codec::kZstdWindow:
      return ZSTD_compressBound(raw);
  }
  return 0;
}

}  // namespace sw::net
