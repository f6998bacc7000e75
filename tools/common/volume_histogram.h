#pragma once
// The histogram a transfer-function editor draws its control points over: counts of the
// volume's normalised scalars v (docs/rendering-contract.md) in `bins` equal bins over
// [0, 1] (v = 1 in the last), NaN samples left out. A volume of more than maxSamples voxels
// is read at a fixed stride, so the cost stays bounded for any volume.

#include <cstdint>
#include <vector>

#include "volume/volume.h"

namespace sw::tools {

std::vector<int64_t> volumeHistogram(const volume::Volume& volume, int bins,
                                     int64_t maxSamples = int64_t{1} << 22);

}  // namespace sw::tools
