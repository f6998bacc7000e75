#pragma once
// What every reader needs besides the path.

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string>

#include "volume/memory_budget.h"
#include "volume/volume.h"

namespace sw::volume {

enum class ByteOrder { kLittle, kBig };

// Raw files carry no header: every fact comes from flags (--raw-dims, --raw-type,
// --raw-spacing, --raw-endian, --raw-offset).
struct RawOptions {
  std::optional<Dims> dims;
  std::optional<SampleType> type;
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  ByteOrder byteOrder = ByteOrder::kLittle;
  uint64_t headerBytes = 0;  // bytes to skip before the samples
};

// How the volume's axes are placed (docs/orientation.md): `voxel`, the contract's voxel axes
// on world axes, or `header`, reordered so that the header's anatomy is on world axes.
enum class Orientation { kVoxel, kHeader };

struct LoadOptions {
  uint64_t memoryBudgetBytes = defaultMemoryBudget();
  RawOptions raw;
  bool progress = true;  // on a terminal only, see core/progress.h
  // Of a 4-D file (a time series), the volume to read: 0 to timepoints - 1 (--timepoint).
  int64_t timepoint = 0;
  Orientation orientation = Orientation::kVoxel;  // --orientation
};

}  // namespace sw::volume
