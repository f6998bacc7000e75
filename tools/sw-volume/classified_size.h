#pragma once
// The memory a volume takes once the shear-warp renderer has classified it for a transfer
// function: the compositor's own ClassifiedVolume for each principal axis, built one at a time
// and measured (ClassifiedVolume::memoryBytes), so the numbers are what sw-render's
// classified_memory_bytes reports for views along that axis, not an estimate that could drift
// from the compositor's layout. The opacity-correction tables, which depend on the views,
// are not included.

#include <array>
#include <cstdint>

#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::tools {

struct ClassifiedSize {
  std::array<uint64_t, 3> perAxis{};  // classified for views along x, y, z
  uint64_t tableBytes = 0;            // the transfer-function table shared by the axes
  uint64_t total() const { return perAxis[0] + perAxis[1] + perAxis[2] + tableBytes; }
};

// Builds each axis's classified volume in turn (at most one exists at a time).
ClassifiedSize classifiedSize(const volume::Volume& volume, const volume::TransferFunction& tf);

}  // namespace sw::tools
