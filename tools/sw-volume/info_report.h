#pragma once
// `sw-volume info`: what shearwall makes of a volume, as text for a person or JSON for a
// script. Both carry the same facts: dimensions, type, spacing, extent, timepoints,
// orientation ("voxel axes" where the header gives none), the reader's note, the sample
// summary (volume_summary.h), and memory: the loaded samples (the memory budget's own
// arithmetic, memory_budget.h) and the classified volumes (classified_size.h).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "sw-volume/classified_size.h"
#include "sw-volume/volume_summary.h"
#include "volume/volume.h"

namespace sw::tools {

struct VolumeReport {
  const volume::Volume* volume = nullptr;
  int64_t timepoints = 1;
  int64_t timepoint = 0;
  uint64_t loadedBytes = 0;
  uint64_t budgetBytes = 0;
  std::string transferFunction;  // canonical text of the TF the classified sizes are for
  SampleSummary samples;
  ClassifiedSize classified;
};

std::string reportText(const VolumeReport& report);
nlohmann::json reportJson(const VolumeReport& report);

}  // namespace sw::tools
