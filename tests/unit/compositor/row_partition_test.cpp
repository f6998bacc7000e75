// Row partitions of a compositor group. Oracles: exact counting (sizes, order, the root's
// share) and sums of known cost profiles.

#include "compositor/row_partition.h"

#include <gtest/gtest.h>

#include <numeric>

namespace sw::compositor {
namespace {

TEST(EqualPartition, SizesDifferByAtMostOneAndTheRootNeverGetsMore) {
  for (int64_t rows : {0, 1, 2, 3, 7, 100, 1023, 1024}) {
    for (int ranks = 1; ranks <= 5; ++ranks) {
      const Partition b = equalPartition(rows, ranks);
      ASSERT_EQ(b.size(), static_cast<size_t>(ranks) + 1);
      EXPECT_EQ(b.front(), 0);
      EXPECT_EQ(b.back(), rows);
      int64_t smallest = rows, largest = 0;
      for (int r = 0; r < ranks; ++r) {
        const int64_t size = b[static_cast<size_t>(r) + 1] - b[static_cast<size_t>(r)];
        EXPECT_GE(size, 0);
        smallest = std::min(smallest, size);
        largest = std::max(largest, size);
      }
      EXPECT_LE(largest - smallest, 1);
      EXPECT_EQ(b[1] - b[0], smallest) << rows << " rows, " << ranks << " ranks";
    }
  }
}

TEST(CostPartition, EqualCostsGiveEqualSectionsAndSkewedCostsMoveTheBoundary) {
  EXPECT_EQ(costPartition(std::vector<double>(100, 1.0), 4), (Partition{0, 25, 50, 75, 100}));
  // Rows 0..49 cost 3 each, rows 50..99 cost 1: half the total (100) is reached at row 33/34.
  std::vector<double> skewed(100, 1.0);
  std::fill(skewed.begin(), skewed.begin() + 50, 3.0);
  const Partition b = costPartition(skewed, 2);
  EXPECT_NEAR(static_cast<double>(b[1]), 100.0 / 3.0, 1.0);
  // All zero (an empty frame): the equal split.
  EXPECT_EQ(costPartition(std::vector<double>(10, 0.0), 3), equalPartition(10, 3));
  // A single expensive row cannot be split: boundaries stay ordered and in range.
  std::vector<double> spike(10, 0.0);
  spike[4] = 1.0;
  const Partition s = costPartition(spike, 4);
  for (size_t i = 1; i < s.size(); ++i) EXPECT_LE(s[i - 1], s[i]);
  EXPECT_EQ(s.back(), 10);
}

TEST(ResampleCosts, KeepsTheProfileShapeAcrossRowCounts) {
  const std::vector<double> costs{1, 2, 3, 4};
  EXPECT_EQ(resampleCosts(costs, 8), (std::vector<double>{1, 1, 2, 2, 3, 3, 4, 4}));
  EXPECT_EQ(resampleCosts(costs, 2), (std::vector<double>{2, 4}));
  EXPECT_TRUE(resampleCosts({}, 5) == std::vector<double>(5, 0.0));
  EXPECT_TRUE(resampleCosts(costs, 0).empty());
}

TEST(FrameRows, RunsFollowThePartsRegionsInOrder) {
  const FrameRows rows({{0, 2, 10, 6}, {0, 0, 0, 0}, {0, 10, 5, 13}});
  EXPECT_EQ(rows.count(), 7);
  const std::vector<RowRun> all = rows.runs(0, 7);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].part, 0);
  EXPECT_EQ(all[0].first, 2);
  EXPECT_EQ(all[0].last, 6);
  EXPECT_EQ(all[1].part, 2);
  EXPECT_EQ(all[1].first, 10);
  EXPECT_EQ(all[1].last, 13);
  const std::vector<RowRun> middle = rows.runs(3, 5);
  ASSERT_EQ(middle.size(), 2u);
  EXPECT_EQ(middle[0].first, 5);
  EXPECT_EQ(middle[0].last, 6);
  EXPECT_EQ(middle[1].first, 10);
  EXPECT_EQ(middle[1].last, 11);
  EXPECT_TRUE(rows.runs(4, 4).empty());
}

}  // namespace
}  // namespace sw::compositor
