#include "net/wire_round_trip.h"

namespace sw::net {

const std::vector<compositor::IntermediateImage>& WireRoundTrip::run(
    const std::vector<compositor::IntermediateImage>& images, Codec codec, PixelFormat format) {
  mDecoded.resize(images.size());
  for (size_t p = 0; p < images.size(); ++p) {
    const compositor::IntermediateImage& image = images[p];
    const compositor::PixelWindow whole{0, 0, image.width(), image.height()};
    encodeRegion(image, whole, codec, format, mSegment, mScratch);
    mDecoded[p].resize(image.width(), image.height(), image.layout());
    mDecoded[p].setTint(image.tint());
    decodeSegment(mSegment, codec, format, mDecoded[p], mScratch);
  }
  return mDecoded;
}

}  // namespace sw::net
