// checkMemoryTotal, the one budget of a run (volume/memory_budget.h). Oracle: sums and
// differences worked out by hand, in the units bytesText prints.

#include "volume/memory_budget.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace sw::volume {
namespace {

std::string errorOf(const std::vector<MemoryItem>& items, uint64_t budget) {
  return test::errorOf([&] { checkMemoryTotal(items, budget, "frame", "lower --quality"); });
}

const uint64_t kMiB = uint64_t{1} << 20;

TEST(MemoryTotal, WithinTheBudgetReturnsTheSum) {
  EXPECT_EQ(checkMemoryTotal({{"a", 3 * kMiB}, {"b", kMiB}}, 4 * kMiB, "frame", ""), 4 * kMiB);
  EXPECT_EQ(checkMemoryTotal({}, 0, "frame", ""), 0u);
}

TEST(MemoryTotal, OverTheBudgetNamesTheTotalTheExcessAndEveryItem) {
  // 3 MiB + 1.5 MiB = 4.5 MiB against 4 MiB: 512 KiB over.
  EXPECT_EQ(errorOf({{"the volume", 3 * kMiB}, {"intermediate image 8x8", 3 * kMiB / 2}}, 4 * kMiB),
            "frame: needs 4.5 MiB in all, 512.0 KiB more than the memory budget of 4.0 MiB "
            "(the volume 3.0 MiB, intermediate image 8x8 1.5 MiB); raise it with "
            "--memory-budget GIB or lower --quality");
}

TEST(MemoryTotal, ASumPast64BitsIsOverAnyBudget) {
  const std::string error =
      errorOf({{"a", UINT64_MAX / 2 + 1}, {"b", UINT64_MAX / 2 + 1}}, UINT64_MAX - 1);
  EXPECT_NE(error.find("1 B more than the memory budget"), std::string::npos) << error;
}

}  // namespace
}  // namespace sw::volume
