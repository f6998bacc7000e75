#pragma once
// What `sw-volume info` says about the samples: their range, percentiles and a coarse
// histogram, in the loaded values (uint8 and uint16 as stored; float32 as loaded, after any
// conversion the reader notes). Non-finite float samples are counted apart and left out of
// the range, the percentiles and the histogram, as the contract's normalisation leaves them
// out of min/max.

#include <array>
#include <cstdint>

#include "volume/volume.h"

namespace sw::tools {

inline constexpr int kHistogramBins = 16;

struct SampleSummary {
  double min = 0.0, max = 0.0;  // over the finite samples (0 and 0 when there are none)
  // The values at or below which 1 %, 50 % and 99 % of the finite samples lie: the sample of
  // rank ceil(p n) (1-based) in sorted order, exactly.
  double p1 = 0.0, p50 = 0.0, p99 = 0.0;
  int64_t finite = 0, nan = 0, infinite = 0;
  // kHistogramBins equal bins over [min, max]; bin b holds min + b w <= x < min + (b + 1) w,
  // the last one also x == max. All samples in bin 0 when min == max.
  std::array<int64_t, kHistogramBins> histogram{};
};

// Reads every sample once (twice for float32, whose percentiles sort a copy of the finite
// samples: a second volume's worth of memory).
SampleSummary summarize(const volume::Volume& volume);

}  // namespace sw::tools
