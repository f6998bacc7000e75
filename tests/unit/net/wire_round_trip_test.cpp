// The in-process wire round trip (net/wire_round_trip.h) that sw-render --format and sw-bench
// trade use: float32 gives back every float exactly (the codecs are lossless), float16 gives
// each channel rounded to the nearest half (the oracle: halfBitsToFloat(floatToHalfBits(v)),
// itself pinned against exact values in codec_test), for both layouts, with layout, size and
// tint kept.

#include "net/wire_round_trip.h"

#include <gtest/gtest.h>

#include "net/half_float.h"

namespace sw::net {
namespace {

using compositor::IntermediateImage;
using compositor::PixelLayout;

// Premultiplied pixels with a patch of zero alpha (what the window codecs skip) and values
// that half precision cannot hold exactly.
IntermediateImage sampleImage(PixelLayout layout) {
  IntermediateImage image(13, 7, layout);
  image.setTint(glm::vec3(0.25f, 0.5f, 1.0f));
  for (int y = 0; y < image.height(); ++y) {
    float* row = image.rowData(y);
    for (int x = 0; x < image.width(); ++x) {
      if (x < 3) continue;  // transparent
      const float a = 0.1f + 0.0612345f * static_cast<float>(x + y);
      for (int c = 0; c + 1 < image.channels(); ++c)
        row[x * image.channels() + c] = a * (0.3f + 0.01f * static_cast<float>(c));
      row[x * image.channels() + image.channels() - 1] = std::min(a, 1.0f);
    }
  }
  return image;
}

TEST(WireRoundTrip, Float32IsExactAndFloat16RoundsEachChannelToTheNearestHalf) {
  for (const PixelLayout layout : {PixelLayout::kRgba, PixelLayout::kLuminanceAlpha}) {
    const std::vector<IntermediateImage> images = {sampleImage(layout), sampleImage(layout)};
    WireRoundTrip wire;
    const std::vector<IntermediateImage>& exact =
        wire.run(images, Codec::kRleWindow, PixelFormat::kFloat32);
    ASSERT_EQ(exact.size(), 2u);
    EXPECT_EQ(exact[1].samples(), images[1].samples());
    const std::vector<IntermediateImage>& half =
        wire.run(images, Codec::kRleWindow, PixelFormat::kFloat16);
    ASSERT_EQ(half.size(), 2u);
    int changed = 0;
    for (size_t p = 0; p < half.size(); ++p) {
      EXPECT_EQ(half[p].width(), images[p].width());
      EXPECT_EQ(half[p].height(), images[p].height());
      EXPECT_EQ(half[p].layout(), layout);
      EXPECT_EQ(half[p].tint(), images[p].tint());
      const std::vector<float>& in = images[p].samples();
      const std::vector<float>& out = half[p].samples();
      ASSERT_EQ(out.size(), in.size());
      for (size_t i = 0; i < in.size(); ++i) {
        EXPECT_EQ(out[i], halfBitsToFloat(floatToHalfBits(in[i]))) << i;
        changed += out[i] != in[i] ? 1 : 0;
      }
    }
    EXPECT_GT(changed, 0);  // the values were chosen so that half precision changes some
  }
}

}  // namespace
}  // namespace sw::net
