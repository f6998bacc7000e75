#include "sw-compositor/group_layout.h"

#include "core/check.h"

namespace sw::tools {

GroupSlot groupSlot(int worldRank, int worldSize, int groups) {
  SW_CHECK(groups >= 1 && groups <= worldSize && worldRank >= 0 && worldRank < worldSize);
  const int base = worldSize / groups, extra = worldSize % groups;
  int first = 0;
  for (int g = 0; g < groups; ++g) {
    const int size = base + (g < extra ? 1 : 0);
    if (worldRank < first + size) return {g, size, worldRank - first};
    first += size;
  }
  SW_CHECK(false);
  return {};
}

}  // namespace sw::tools
