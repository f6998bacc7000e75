#include "compositor/row_partition.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace sw::compositor {

const char* partitionModeName(PartitionMode mode) {
  return mode == PartitionMode::kEqual ? "equal" : "cost";
}

Partition equalPartition(int64_t rows, int ranks) {
  SW_CHECK(ranks > 0 && rows >= 0);
  const int64_t base = rows / ranks, extra = rows % ranks;
  Partition bounds(static_cast<size_t>(ranks) + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    // The `extra` larger sections go to the last ranks, so rank 0 is never above the mean.
    const int64_t size = base + (r >= ranks - extra ? 1 : 0);
    bounds[static_cast<size_t>(r) + 1] = bounds[static_cast<size_t>(r)] + size;
  }
  return bounds;
}

Partition costPartition(const std::vector<double>& rowCost, int ranks) {
  SW_CHECK(ranks > 0);
  const int64_t rows = static_cast<int64_t>(rowCost.size());
  std::vector<double> prefix(rowCost.size() + 1, 0.0);
  for (size_t y = 0; y < rowCost.size(); ++y) prefix[y + 1] = prefix[y] + std::max(0.0, rowCost[y]);
  const double total = prefix.back();
  if (!(total > 0.0) || !std::isfinite(total)) return equalPartition(rows, ranks);
  Partition bounds(static_cast<size_t>(ranks) + 1, 0);
  bounds.back() = rows;
  for (int r = 1; r < ranks; ++r) {
    const double target = total * static_cast<double>(r) / static_cast<double>(ranks);
    // The boundary whose prefix sum is closest to the target.
    const auto it = std::lower_bound(prefix.begin(), prefix.end(), target);
    int64_t b = it - prefix.begin();
    if (b > 0 &&
        target - prefix[static_cast<size_t>(b) - 1] < prefix[static_cast<size_t>(b)] - target)
      --b;
    bounds[static_cast<size_t>(r)] = std::clamp(b, bounds[static_cast<size_t>(r) - 1], rows);
  }
  return bounds;
}

std::vector<double> resampleCosts(const std::vector<double>& rowCost, int64_t rows) {
  std::vector<double> out(static_cast<size_t>(std::max<int64_t>(rows, 0)), 0.0);
  if (rowCost.empty() || rows <= 0) return out;
  const double scale = static_cast<double>(rowCost.size()) / static_cast<double>(rows);
  for (int64_t y = 0; y < rows; ++y) {
    const size_t source =
        std::min(rowCost.size() - 1, static_cast<size_t>((static_cast<double>(y) + 0.5) * scale));
    out[static_cast<size_t>(y)] = rowCost[source];
  }
  return out;
}

FrameRows::FrameRows(const std::vector<PixelWindow>& regions) : mRegions(regions) {
  for (const PixelWindow& w : mRegions) {
    mStart.push_back(mCount);
    mCount += w.empty() ? 0 : w.y1 - w.y0;
  }
}

std::vector<RowRun> FrameRows::runs(int64_t begin, int64_t end) const {
  SW_CHECK(0 <= begin && begin <= end && end <= mCount);
  std::vector<RowRun> result;
  for (size_t p = 0; p < mRegions.size(); ++p) {
    if (mRegions[p].empty()) continue;
    const int64_t start = mStart[p], stop = start + (mRegions[p].y1 - mRegions[p].y0);
    const int64_t a = std::max(begin, start), b = std::min(end, stop);
    if (a < b)
      result.push_back({static_cast<int>(p), mRegions[p].y0 + static_cast<int>(a - start),
                        mRegions[p].y0 + static_cast<int>(b - start)});
  }
  return result;
}

}  // namespace sw::compositor
