// Fuzz target: every codec's segment decoder (src/net/codec.h). The first kControlBytes bytes
// choose the codec, pixel format and layout (each modulo one more than the enum holds, so an
// out-of-range value off the network is tried too), the image size (up to 64 x 64) and the
// segment's window (signed, so windows outside the image and inverted ones occur); the rest
// is the segment's bytes. Odd inputs decode through a CodecScratch that an earlier decode of
// the same input has already grown, the frame loop's path.
#include <cstring>

#include "compositor/intermediate_image.h"
#include "core/error.h"
#include "fuzz_support.h"
#include "net/codec.h"

namespace {

constexpr size_t kControlBytes = 10;

struct Control {
  sw::net::Codec codec;
  sw::net::PixelFormat format;
  sw::compositor::PixelLayout layout;
  int width, height;
  sw::compositor::PixelWindow window;
  bool reuseScratch;
};

Control control(const uint8_t* c) {
  const auto window = [&](int i) { return static_cast<int>(static_cast<int8_t>(c[i])); };
  return {static_cast<sw::net::Codec>(c[0] % 6),
          static_cast<sw::net::PixelFormat>(c[1] % 3),
          static_cast<sw::compositor::PixelLayout>(c[2] % 3),
          1 + c[3] % 64,
          1 + c[4] % 64,
          {window(5), window(6), window(7), window(8)},
          (c[9] & 1) != 0};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < kControlBytes) return 0;
  const Control c = control(data);
  sw::net::EncodedSegment segment;
  segment.window = c.window;
  segment.bytes.assign(data + kControlBytes, data + size);
  segment.layout = c.layout;
  const auto imageLayout =
      static_cast<int>(c.layout) > 1 ? sw::compositor::PixelLayout::kRgba : c.layout;
  sw::compositor::IntermediateImage image(c.width, c.height, imageLayout);
  try {
    if (c.reuseScratch) {
      sw::net::CodecScratch scratch;
      try {
        sw::net::decodeSegment(segment, c.codec, c.format, image, scratch);
      } catch (const sw::Error&) {
      }
      sw::net::decodeSegment(segment, c.codec, c.format, image, scratch);
    } else {
      sw::net::decodeSegment(segment, c.codec, c.format, image);
    }
  } catch (const sw::Error&) {
  }
  return 0;
}
