// The TF editor's histogram (tools/common/volume_histogram.h) against counts made by hand: a
// volume whose samples are known (uint8 ramps and a float volume with NaN), so each bin's
// count is worked out from the contract's normalisation (x / 255; NaN left out).

#include "common/volume_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace sw::tools {
namespace {

TEST(VolumeHistogram, CountsEveryUint8ValueInItsBin) {
  volume::Volume v(volume::SampleType::kUint8, volume::Dims{256, 2, 1}, {1, 1, 1});
  for (int i = 0; i < 512; ++i) v.samples<uint8_t>()[i] = static_cast<uint8_t>(i % 256);
  v.finalize();
  const std::vector<int64_t> h = volumeHistogram(v, 4);
  // x / 255 in [0, 0.25) for x <= 63, [0.25, 0.5) for 64..127, ...; 255 lands in the last bin.
  EXPECT_EQ(h, (std::vector<int64_t>{128, 128, 128, 128}));
}

TEST(VolumeHistogram, LeavesNanOutAndStridesLargeVolumes) {
  volume::Volume v(volume::SampleType::kFloat32, volume::Dims{10, 1, 1}, {1, 1, 1});
  float* s = v.samples<float>();
  for (int i = 0; i < 10; ++i) s[i] = static_cast<float>(i);
  s[3] = std::nanf("");
  v.finalize();
  const std::vector<int64_t> all = volumeHistogram(v, 2);
  EXPECT_EQ(std::accumulate(all.begin(), all.end(), int64_t{0}), 9);
  const std::vector<int64_t> strided = volumeHistogram(v, 2, 5);  // every second sample
  EXPECT_EQ(strided, (std::vector<int64_t>{3, 2}));               // 0, 2, 4 below 0.5; 6, 8 above
}

}  // namespace
}  // namespace sw::tools
