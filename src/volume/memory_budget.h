#pragma once
// Sizes from files and flags are checked against a memory budget before anything is
// allocated, so a header claiming 65536^3 samples is an error, not an allocation failure.

#include <cstdint>
#include <string>

#include "volume/volume.h"

namespace sw::volume {

// Default budget: 3/4 of physical memory, at most 64 GiB.
uint64_t defaultMemoryBudget();

// Throws sw::Error naming `where` when dims are non-positive, their product overflows, or the
// samples would need more than budgetBytes. Returns the byte count.
uint64_t checkMemoryBudget(const Dims& dims, SampleType type, uint64_t budgetBytes,
                           const std::string& where);

std::string bytesText(uint64_t bytes);  // "1.3 GiB"

}  // namespace sw::volume
