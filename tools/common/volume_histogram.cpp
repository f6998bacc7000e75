#include "common/volume_histogram.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace sw::tools {

std::vector<int64_t> volumeHistogram(const volume::Volume& volume, int bins, int64_t maxSamples) {
  SW_CHECK(bins > 0 && maxSamples > 0);
  std::vector<int64_t> counts(static_cast<size_t>(bins), 0);
  const int64_t voxels = volume.voxelCount();
  const int64_t stride = std::max<int64_t>(1, (voxels + maxSamples - 1) / maxSamples);
  for (int64_t i = 0; i < voxels; i += stride) {
    const double v = volume.normalized(i);
    if (std::isnan(v)) continue;
    const int bin = std::clamp(static_cast<int>(v * bins), 0, bins - 1);
    ++counts[static_cast<size_t>(bin)];
  }
  return counts;
}

}  // namespace sw::tools
