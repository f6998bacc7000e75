#pragma once
// Sizes from files and flags are checked against a memory budget before anything is
// allocated, so a header claiming 65536^3 samples is an error, not an allocation failure.

#include <cstdint>
#include <string>
#include <vector>

#include "volume/volume.h"

namespace sw::volume {

// Default budget: 3/4 of physical memory, at most 64 GiB.
uint64_t defaultMemoryBudget();

// Throws sw::Error naming `where` when dims are non-positive, their product overflows, or the
// samples would need more than budgetBytes. Returns the byte count.
uint64_t checkMemoryBudget(const Dims& dims, SampleType type, uint64_t budgetBytes,
                           const std::string& where);

std::string bytesText(uint64_t bytes);  // "1.3 GiB"

// One thing a run will hold in memory: what it is, for the error, and its size in bytes
// (exact, or an upper bound where the exact size is known only once it is built).
struct MemoryItem {
  std::string what;
  uint64_t bytes = 0;
};

// The one budget of a run (docs/architecture.md, "Memory"): everything it will hold at once,
// summed before any of it is allocated. Throws sw::Error naming `where` when the items need
// more than budgetBytes: the total, by how much it is over, and every item with its size,
// then "raise it with --memory-budget GIB" and `fix` (another way out, may be empty).
// Returns the total (a sum past 2^64 counts as 2^64 - 1, which no budget holds).
uint64_t checkMemoryTotal(const std::vector<MemoryItem>& items, uint64_t budgetBytes,
                          const std::string& where, const std::string& fix);

}  // namespace sw::volume
