#pragma once
// How a compositor group splits one frame's intermediate rows into sections, one per rank
// (Schulze & Lang, section 4: contiguous sections of scanlines, each rank compositing its
// own). The rows of a frame are the rows of every part's region, part after part, numbered
// 0 .. rows-1 ("frame rows"); a partition is the list of section boundaries
// 0 = b_0 <= b_1 <= ... <= b_n = rows, rank r getting frame rows [b_r, b_{r+1}).
//
// equal: the paper's split, sizes differing by at most one row, the root (rank 0) getting
//   the smaller sections because it also gathers, encodes and sends.
// cost:  the paper's future work: sections of equal measured cost, from the per-row cost of
//   the previous frame resampled onto this frame's rows (a rotation changes the row count
//   and shifts the content slowly, so last frame's profile predicts this one's).

#include <cstdint>
#include <vector>

#include "compositor/intermediate_image.h"

namespace sw::compositor {

enum class PartitionMode { kEqual, kCost };
const char* partitionModeName(PartitionMode mode);  // "equal", "cost"

using Partition = std::vector<int64_t>;  // ranks + 1 boundaries

Partition equalPartition(int64_t rows, int ranks);
// rowCost has one non-negative entry per frame row; ranks get equal sums (to the row).
// Falls back to equalPartition when every cost is zero.
Partition costPartition(const std::vector<double>& rowCost, int ranks);
// A cost profile of any length mapped onto `rows` rows by position (piecewise constant,
// area-preserving up to scale: only the shape matters for costPartition).
std::vector<double> resampleCosts(const std::vector<double>& rowCost, int64_t rows);

// One contiguous run of rows of one part: part `part`, intermediate rows [first, last).
struct RowRun {
  int part = 0;
  int first = 0, last = 0;
};

// The frame rows of a plan: each part's region rows in part order.
class FrameRows {
 public:
  explicit FrameRows(const std::vector<PixelWindow>& regions);
  int64_t count() const { return mCount; }
  // Frame rows [begin, end) as runs of part rows, in order.
  std::vector<RowRun> runs(int64_t begin, int64_t end) const;

 private:
  std::vector<PixelWindow> mRegions;
  std::vector<int64_t> mStart;  // first frame row of each part
  int64_t mCount = 0;
};

}  // namespace sw::compositor
