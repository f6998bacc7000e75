#pragma once
// Codecs for the float intermediate image (compositor/intermediate_image.h), in either of its
// layouts, on its way from the compositing ranks to the display. This is the experiment of
// Schulze & Lang's Fig. 10: raw pixels vs run-length encoding of the whole image vs
// run-length encoding of only the touched window, here with LZ4 and zstd over the window as
// well.
//
// Each MPI rank composites a contiguous range of intermediate rows (its section) and encodes
// that section on its own, concurrently with the other ranks and threads, so every function
// here is reentrant: no globals, no shared state, no caches. The display decodes every
// segment it receives into one image that it sized and cleared itself.
//
// Wire data. A segment's bytes hold the pixels of segment.window, row-major, top row first
// (the image's row 0), each pixel as the image's C = channels() numbers in layout order:
//   kRgba            C = 4: r, g, b, a
//   kLuminanceAlpha  C = 2: l, a (the tint is not in the pixels: colour = tint * l)
// Every number is little-endian whatever the host (core/little_endian.h; a byte swap on a
// big-endian host, a plain copy of float32 on a little-endian one):
//   kFloat32: C x IEEE binary32 = 4C bytes per pixel (16 RGBA, 8 luminance-alpha), lossless
//             (bit-identical, -0.0, denormals and NaN payloads included).
//   kFloat16: C x IEEE binary16 = 2C bytes per pixel (8 RGBA, 4 luminance-alpha), lossy:
//             round to nearest even (half_float.h), relative error <= 2^-11 for values in the
//             normal half range [2^-14, 65504]; inf and NaN stay inf and NaN, larger values
//             become inf.
// Neither the window nor the layout is in these bytes: the window travels in the framing,
// the layout (and the tint) once per frame in the FrameReply (protocol.h). The same bytes
// read with the other layout would be other pixels, so EncodedSegment::layout carries the
// layout in memory and decoding refuses an image of any other layout.
//
// Codecs ("pixel bytes" below: the window's pixels in the wire layout above):
//   raw          window = region. The pixel bytes.
//   rle-image    window = region. The RLE stream below over the region's pixels.
//   rle-window   window = the touched window (below). The RLE stream over its pixels.
//   lz4-window   window = the touched window. One LZ4 block (LZ4_compress_default, no frame)
//                of the pixel bytes in byte planes (below).
//   zstd-window  window = the touched window. One zstd frame (level 1, content size
//                recorded) of the pixel bytes in byte planes.
// Touched window: the smallest window inside the region holding every pixel whose C floats
// are not all bitwise zero (so, unlike IntermediateImage::touchedWindow, a pixel with colour
// or luminance but zero alpha, or with -0.0, still counts: the codecs stay lossless). When no
// pixel is touched the window is empty ({region.x0, region.y0, region.x0, region.y0}) and
// there are no bytes at all. Every codec gives an empty window no bytes.
//
// RLE stream: a sequence of tokens covering the window's pixels in row-major order (runs
// continue across rows):
//   token = varint zeros, varint literals, literals x pixel
// `zeros` pixels whose bytes in the pixel format are all zero (all C numbers: for float16 all
// 2C bytes, so a value that rounds to +0 counts as zero), then `literals` pixels sent as they
// are (C numbers each). Varints are unsigned LEB128 (7 bits per byte, low group first, high
// bit set on all but the last byte), at most 10 bytes. The encoder is greedy (maximal runs),
// so every token but the first has zeros >= 1 and every token but the last has literals >= 1;
// a token covering no pixel is invalid. The stream ends exactly at the window's last pixel:
// nothing may follow.
//
// Byte planes before LZ4 and zstd: the pixel bytes are CN numbers (N pixels x C channels in
// layout order) of E bytes (4 for float32, 2 for float16); they are sent as E planes of CN
// bytes, plane k holding byte k (k = 0 the least significant) of every number in pixel and
// channel order (byte k of number Cp + c at k * CN + Cp + c). Exponent and high mantissa
// bytes, which change slowly across an image, end up together, apart from the noisy low
// mantissa bytes. Measured with sw-codec-bench on RGBA images (engine phantom, 1024x1024
// screen at quality 4, about 1.04 M intermediate pixels per frame, 90 frames; median MB per
// frame, the raw float32 image being 16.6 MB) for these planes / interleaved pixels / 16
// planes by pixel byte (one per channel and byte, the other shuffle tried):
//                        float32 lz4      float32 zstd     float16 lz4      float16 zstd
//   colour TF (README)   4.86/7.48/4.84   4.49/6.28/4.40   1.05/1.49/1.13   0.755/0.874/0.749
//   grey ramp TF         4.49/4.87/4.84   4.10/3.48/4.24   0.78/1.02/1.06   0.568/0.626/0.708
// (colour TF: --tf 0:0:0:0:0,0.2:0:0:0:0,0.5:1:0.8:0.6:0.1,1:1:1:1:0.6; grey: --tf ramp.)
// Planes save 14-35% against interleaved pixels with a coloured TF; interleaved wins only for
// zstd float32 on the grey ramp (by 15%), whose r = g = b repeats each float within a pixel
// (a luminance-alpha image of a grey TF has no such repetition: l is sent once).
// Time: gathering into planes costs about what the plain copy does, so LZ4 encodes in the
// same 8-17 ms and zstd, having less to compress, in 13-19 ms against 15-34 ms; decoding pays
// 3-5 ms for the un-shuffle (LZ4 6-9 ms against 2-3.5 ms). One thread on the 2-core build
// machine while other builds ran, so times are good to about a factor 1.5. These 4 planes
// are kept over the 16: smaller in 5 of the 8 cases (by up to 26%), at most 2% larger in the
// other 3.
//
// Decoding validates everything that came over the network and throws sw::Error naming the
// codec, the format, the layout, the window and what is wrong (an image of another layout
// than the segment's, window outside the image or inverted, bytes truncated or trailing, a run
// past the window's end, an over-long varint, a compressed block that does not decode to
// exactly the window's size). Every size is the window's pixel count times the layout's C
// numbers of E bytes. It writes only inside the window, reads only `bytes`, and allocates at
// most the window's pixel bytes (a CodecScratch in use that has to grow takes up to a quarter
// more, never more than the image's pixel bytes), all of it only after the window and the
// layout have been checked against the image.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "compositor/intermediate_image.h"

namespace sw::net {

enum class Codec : uint8_t {
  kRaw = 0,
  kRleImage = 1,
  kRleWindow = 2,
  kLz4Window = 3,
  kZstdWindow = 4
};
enum class PixelFormat : uint8_t { kFloat32 = 0, kFloat16 = 1 };  // float16: lossy, half the bytes

// "raw", "rle-image", "rle-window", "lz4-window", "zstd-window"; "unknown" for a value outside
// the enum (a byte off the network).
const char* codecName(Codec codec);
std::optional<Codec> parseCodec(std::string_view name);
// "float32", "float16"; "unknown" outside the enum.
const char* pixelFormatName(PixelFormat format);
std::optional<PixelFormat> parsePixelFormat(std::string_view name);
// Bytes of one pixel on the wire: channelsOf(layout) x 4 (float32) or x 2 (float16), so 16,
// 8 (RGBA) or 8, 4 (luminance-alpha).
size_t bytesPerPixel(PixelFormat format, compositor::PixelLayout layout);

// One independently decodable piece of an intermediate image: the pixels of `window` (which
// lies inside the region it was encoded from), in the wire form above.
struct EncodedSegment {
  compositor::PixelWindow window;
  std::vector<uint8_t> bytes;
  // The layout `bytes` are in. Not part of the segment's wire form (protocol.h writeSegment):
  // encodeRegion sets it from the image, decodeFrameReply from the reply's layout.
  compositor::PixelLayout layout = compositor::PixelLayout::kRgba;
};

// Encodes the part `region` of `image`, in the image's layout. The region must lie inside the
// image with x0 <= x1 and y0 <= y1 (a programming error otherwise: SW_CHECK); it may be
// empty. Throws sw::Error only for a window too large for LZ4's 32-bit sizes (about 2 GB of
// pixel bytes).
EncodedSegment encodeRegion(const compositor::IntermediateImage& image,
                            const compositor::PixelWindow& region, Codec codec, PixelFormat format);

// Writes segment.window of `image` (sized by the caller with segment.layout, and kept zero
// outside the windows it receives); every pixel of the window is written, zeros included.
// Throws sw::Error for anything malformed (see above), including a codec, format or layout
// value outside the enums and an image whose layout is not segment.layout (nothing is written
// then); on any other throw, pixels of the window may have been partly written.
void decodeSegment(const EncodedSegment& segment, Codec codec, PixelFormat format,
                   compositor::IntermediateImage& image);

// Working memory kept between calls. The calls above allocate their buffers afresh, and glibc
// maps a block of 16 MB straight from the kernel and page-faults it in on first use: a raw
// float32 encode of a 1024x1021 image measured 29-35 ms that way against 1.5-1.9 ms with the
// buffers reused (sw-codec-bench on the build machine). A frame loop keeps one CodecScratch and
// one EncodedSegment per thread (never shared between threads) and uses the overloads below,
// which reuse their capacity, so that after the largest frame nothing is allocated.
struct CodecScratch {
  std::vector<uint8_t> planes;  // LZ4 / zstd byte planes; only ever grows
};

// As above; `segment`'s previous contents are replaced, its capacity reused.
void encodeRegion(const compositor::IntermediateImage& image, const compositor::PixelWindow& region,
                  Codec codec, PixelFormat format, EncodedSegment& segment, CodecScratch& scratch);
void decodeSegment(const EncodedSegment& segment, Codec codec, PixelFormat format,
                   compositor::IntermediateImage& image, CodecScratch& scratch);

// The most bytes encodeRegion can produce for a window of `pixels` pixels in `layout`, so a
// receiver can bound its buffers before anything arrives. pixels >= 0.
size_t maxEncodedBytes(Codec codec, PixelFormat format, compositor::PixelLayout layout,
                       int64_t pixels);

}  // namespace sw::net
