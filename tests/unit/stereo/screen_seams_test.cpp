// Seams between screens. Oracles: pairs of screens built with a known offset (a CAVE corner
// where one wall stops short or runs past, coplanar tiles pulled apart or pushed together,
// tiles shifted in depth); the reported distance is that offset to 1e-12 m (rounding of
// metre-sized coordinates).

#include "stereo/screen_seams.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/vector_relational.hpp>
#include <string>
#include <utility>
#include <vector>

namespace sw::stereo {
namespace {

Screen front() {
  return screenFromCorners("front", {-1.5, 0, -1.5}, {1.5, 0, -1.5}, {-1.5, 3, -1.5});
}
Screen leftWall(double frontZ) {
  return screenFromCorners("left", {-1.5, 0, 1.5}, {-1.5, 0, frontZ}, {-1.5, 3, 1.5});
}

TEST(ScreenSeams, ExactCaveCornerIsFine) {
  EXPECT_FALSE(edgeSeamProblem(front(), leftWall(-1.5)));
  EXPECT_FALSE(edgeSeamProblem(leftWall(-1.5), front()));
  EXPECT_FALSE(coplanarOverlapArea(front(), leftWall(-1.5)));
}

TEST(ScreenSeams, WallStoppingShortLeavesAGap) {
  const auto seam = edgeSeamProblem(front(), leftWall(-1.497));
  ASSERT_TRUE(seam);
  EXPECT_EQ(seam->kind, SeamKind::kGap);
  EXPECT_NEAR(seam->distance, 0.003, 1e-12);
  EXPECT_EQ(seam->edgeA, "left");
  EXPECT_EQ(seam->edgeB, "right");
}

TEST(ScreenSeams, WallRunningPastOverlaps) {
  const auto seam = edgeSeamProblem(front(), leftWall(-1.506));
  ASSERT_TRUE(seam);
  EXPECT_EQ(seam->kind, SeamKind::kOverlap);
  EXPECT_NEAR(seam->distance, 0.006, 1e-12);
}

TEST(ScreenSeams, ToleranceAndReachBoundTheCheck) {
  EXPECT_FALSE(edgeSeamProblem(front(), leftWall(-1.4996)));  // 0.4 mm: one edge
  EXPECT_TRUE(edgeSeamProblem(front(), leftWall(-1.4994)));   // 0.6 mm: a crack
  EXPECT_TRUE(edgeSeamProblem(front(), leftWall(-1.491)));    // 9 mm
  EXPECT_FALSE(edgeSeamProblem(front(), leftWall(-1.489)));   // 11 mm: apart, on purpose
}

TEST(ScreenSeams, CoplanarTilesGapOverlapAndDepth) {
  const Screen a = screenFromCorners("a", {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  auto tileAt = [](double x, double z) {
    return screenFromCorners("b", {x, 0, z}, {x + 1, 0, z}, {x, 1, z});
  };
  EXPECT_FALSE(edgeSeamProblem(a, tileAt(1.0, 0.0)));
  EXPECT_FALSE(coplanarOverlapArea(a, tileAt(1.0, 0.0)));
  const auto gap = edgeSeamProblem(a, tileAt(1.004, 0.0));
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->kind, SeamKind::kGap);
  EXPECT_NEAR(gap->distance, 0.004, 1e-12);
  const auto overlap = edgeSeamProblem(a, tileAt(0.996, 0.0));
  ASSERT_TRUE(overlap);
  EXPECT_EQ(overlap->kind, SeamKind::kOverlap);
  // A tile 3 mm in front of its neighbour: neither a gap nor an overlap in the plane.
  const auto depth = edgeSeamProblem(a, tileAt(1.0, 0.003));
  ASSERT_TRUE(depth);
  EXPECT_EQ(depth->kind, SeamKind::kMisaligned);
  // Sliding along the shared edge is fine (staggered tiles).
  EXPECT_FALSE(edgeSeamProblem(a, screenFromCorners("b", {1, 0.3, 0}, {2, 0.3, 0}, {1, 1.3, 0})));
}

TEST(ScreenSeams, CoplanarAreaOverlap) {
  const Screen a = screenFromCorners("a", {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  // Overlapping by a 0.2 m x 0.5 m rectangle: beyond the edge check's reach, caught here.
  const Screen b = screenFromCorners("b", {0.8, 0.5, 0}, {1.8, 0.5, 0}, {0.8, 1.5, 0});
  EXPECT_FALSE(edgeSeamProblem(a, b));
  const auto area = coplanarOverlapArea(a, b);
  ASSERT_TRUE(area);
  EXPECT_NEAR(*area, 0.1, 1e-12);
  // A screen turned 45 degrees inside another, facing the other way (still one plane).
  const Screen turned = screenFromCentre("t", {0.5, 0.5, 0}, 0.3, 0.3, 180.0, 0.0, 45.0);
  EXPECT_TRUE(coplanarOverlapArea(a, turned));
  // Overlap within the tolerance is not reported.
  EXPECT_FALSE(
      coplanarOverlapArea(a, screenFromCorners("c", {0.9996, 0, 0}, {2, 0, 0}, {0.9996, 1, 0})));
  // Parallel but 5 cm apart in depth: not coplanar.
  EXPECT_FALSE(coplanarOverlapArea(
      a, screenFromCorners("d", {0.5, 0, 0.05}, {1.5, 0, 0.05}, {0.5, 1, 0.05})));
}

// nearbyScreenPairs against the definition it states, by brute force over every pair:
// screens of 1 cm to 20 m (so the grid's levels mix), many of them touching or overlapping,
// in random orientations. Also: every pair with a seam problem or an overlap is among them.
TEST(ScreenSeams, NearbyPairsAreExactlyThePairsWhoseGrownBoxesMeet) {
  uint64_t state = 42;
  const auto uniform = [&state](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  std::vector<Screen> screens;
  for (int i = 0; i < 400; ++i) {
    const double size = std::exp(uniform(std::log(0.01), std::log(20.0)));
    screens.push_back(screenFromCentre(
        "s" + std::to_string(i), glm::dvec3(uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)), size,
        size * uniform(0.5, 1.5), uniform(-180, 180), uniform(-90, 90), uniform(-180, 180)));
  }
  const auto box = [](const Screen& s) {
    glm::dvec3 low = s.lowerLeftRoom, high = s.lowerLeftRoom;
    for (const glm::dvec3& c : {s.lowerRightRoom, s.upperLeftRoom, s.upperRightRoom()}) {
      low = glm::min(low, c);
      high = glm::max(high, c);
    }
    return std::pair(low - glm::dvec3(kSeamReach), high + glm::dvec3(kSeamReach));
  };
  std::vector<std::pair<size_t, size_t>> expected;
  for (size_t j = 0; j < screens.size(); ++j)
    for (size_t i = 0; i < j; ++i) {
      const auto [lowA, highA] = box(screens[i]);
      const auto [lowB, highB] = box(screens[j]);
      if (glm::all(glm::lessThanEqual(lowA, highB)) && glm::all(glm::lessThanEqual(lowB, highA)))
        expected.emplace_back(i, j);
      else
        EXPECT_FALSE(edgeSeamProblem(screens[i], screens[j]) ||
                     coplanarOverlapArea(screens[i], screens[j]));
    }
  EXPECT_EQ(nearbyScreenPairs(screens), expected);
  EXPECT_GT(expected.size(), 100u);  // the case is not trivial
}

}  // namespace
}  // namespace sw::stereo
