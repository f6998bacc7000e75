// paretoFront (tools/sw-bench/pareto_front.h) against its definition checked pair by pair: a
// point is on the front when it has a score and no point of its group is at least as fast and
// at least as accurate and strictly better in one of the two. Points come from a fixed linear
// congruential sequence on a coarse grid, so that equal times, equal scores and exact
// duplicates all occur; a few scores are NaN (a setting whose error is undefined).

#include "sw-bench/pareto_front.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sw::bench {
namespace {

std::vector<size_t> bruteForceFront(const std::vector<TradePoint>& points) {
  std::vector<size_t> front;
  for (size_t i = 0; i < points.size(); ++i) {
    const TradePoint& p = points[i];
    if (std::isnan(p.score)) continue;
    bool beaten = false;
    for (const TradePoint& q : points) {
      if (q.group != p.group || std::isnan(q.score)) continue;
      beaten = beaten || (q.ms <= p.ms && q.score >= p.score && (q.ms < p.ms || q.score > p.score));
    }
    if (!beaten) front.push_back(i);
  }
  return front;
}

std::vector<TradePoint> gridPoints(uint32_t seed, size_t count, size_t groups) {
  std::vector<TradePoint> points;
  uint32_t state = seed;
  const auto next = [&](uint32_t modulus) {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) % modulus;
  };
  for (size_t i = 0; i < count; ++i) {
    TradePoint p{next(static_cast<uint32_t>(groups)), 0.5 * next(12), 20.0 + next(9)};
    if (next(17) == 0) p.score = std::numeric_limits<double>::quiet_NaN();
    points.push_back(p);
  }
  return points;
}

TEST(ParetoFront, MatchesTheDefinitionOnGridsWithTies) {
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    const std::vector<TradePoint> points = gridPoints(seed, 1 + seed % 40, 1 + seed % 4);
    EXPECT_EQ(paretoFront(points), bruteForceFront(points)) << "seed " << seed;
  }
}

TEST(ParetoFront, KeepsEqualPointsAndDropsDominatedOnes) {
  const std::vector<TradePoint> points = {
      {0, 1.0, 30.0}, {0, 1.0, 30.0}, {0, 2.0, 30.0}, {0, 2.0, 35.0},
      {0, 0.5, 20.0}, {1, 9.0, 10.0},  // alone in its group: on the front whatever its numbers
  };
  EXPECT_EQ(paretoFront(points), (std::vector<size_t>{0, 1, 3, 4, 5}));
  EXPECT_TRUE(paretoFront({}).empty());
}

}  // namespace
}  // namespace sw::bench
