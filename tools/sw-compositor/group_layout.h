#pragma once
// How sw-compositor splits MPI_COMM_WORLD into one group per pipe: K endpoints, N ranks,
// contiguous blocks of ranks, sizes as equal as possible (the first N mod K groups one
// larger), each at least one rank. Kept apart from main() so it is tested without mpirun.

#include <vector>

namespace sw::tools {

struct GroupSlot {
  int group = 0;      // which endpoint this world rank serves
  int groupSize = 1;  // ranks in that group
  int rankInGroup = 0;
};

// Requires 1 <= groups <= worldSize.
GroupSlot groupSlot(int worldRank, int worldSize, int groups);

}  // namespace sw::tools
