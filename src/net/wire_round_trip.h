#pragma once
// A frame's intermediate images as a display decodes them from the compositors' replies,
// without sockets: each image encoded whole and decoded again. The codecs are lossless in
// float32; in float16 every channel is rounded to half precision (half_float.h), which is the
// intermediate-image precision a user trades for half the bytes on the wire
// (docs/speed-vs-accuracy.md). sw-render --format float16 and sw-bench trade use it to show in
// process what a display receiving that format shows.

#include <vector>

#include "compositor/intermediate_image.h"
#include "net/codec.h"

namespace sw::net {

class WireRoundTrip {
 public:
  // The images after a round trip through `codec` in `format`, in the same layouts and tints;
  // valid until the next call. Keeps its buffers between calls (codec.h, CodecScratch).
  const std::vector<compositor::IntermediateImage>& run(
      const std::vector<compositor::IntermediateImage>& images, Codec codec, PixelFormat format);

 private:
  std::vector<compositor::IntermediateImage> mDecoded;
  EncodedSegment mSegment;
  CodecScratch mScratch;
};

}  // namespace sw::net
