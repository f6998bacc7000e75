// The interaction quality policy (tools/common/interaction_quality.h) driven with made-up
// times: its oracle is the rule the header states (coarse while moving, one refined frame
// after settleS of quiet, nothing while nothing changed), step by step.

#include "common/interaction_quality.h"

#include <gtest/gtest.h>

namespace sw::tools {
namespace {

constexpr double kRefined = 2.0;

TEST(InteractionQuality, DrawsOnceRefinedThenNothingUntilAChange) {
  InteractionQuality policy;
  EXPECT_EQ(policy.frameQuality(0.0, kRefined), kRefined);  // the first frame
  policy.drawn(0.0, kRefined);
  EXPECT_EQ(policy.frameQuality(1.0, kRefined), std::nullopt);
  policy.changed();  // a TF edit: refined at once, not coarse
  EXPECT_EQ(policy.frameQuality(1.0, kRefined), kRefined);
  policy.drawn(1.0, kRefined);
  EXPECT_EQ(policy.frameQuality(1.01, kRefined), std::nullopt);
}

TEST(InteractionQuality, CoarseWhileMovingRefinedOnceSettled) {
  InteractionSettings settings;
  settings.coarseFactor = 0.5;
  settings.coarseFloor = 0.25;
  settings.settleS = 0.2;
  InteractionQuality policy(settings);
  policy.drawn(0.0, kRefined);
  policy.moved(10.0);
  EXPECT_EQ(policy.frameQuality(10.0, kRefined), 1.0);
  policy.drawn(10.0, kRefined);
  // Still within the settle time and no new motion: the coarse image stays.
  EXPECT_EQ(policy.frameQuality(10.1, kRefined), std::nullopt);
  policy.moved(10.15);
  EXPECT_EQ(policy.frameQuality(10.16, kRefined), 1.0);
  policy.drawn(10.16, kRefined);
  EXPECT_EQ(policy.frameQuality(10.3, kRefined), std::nullopt);  // 0.15 s after the motion
  EXPECT_EQ(policy.frameQuality(10.36, kRefined), kRefined);     // settled: refine once
  policy.drawn(10.36, kRefined);
  EXPECT_EQ(policy.frameQuality(11.0, kRefined), std::nullopt);
}

TEST(InteractionQuality, CoarseQualityStaysBetweenTheFloorAndTheRefinedQuality) {
  InteractionQuality policy;  // factor 0.5, floor 0.25
  EXPECT_EQ(policy.coarseQuality(4.0), 2.0);
  EXPECT_EQ(policy.coarseQuality(0.4), 0.25);
  EXPECT_EQ(policy.coarseQuality(0.1), 0.1);  // the floor would be finer than asked for
}

TEST(InteractionQuality, AMotionAtTheRefinedFloorNeedsNoSecondFrame) {
  InteractionQuality policy;
  policy.drawn(0.0, 0.2);
  policy.moved(1.0);
  EXPECT_EQ(policy.frameQuality(1.0, 0.2), 0.2);  // coarse equals refined here
  policy.drawn(1.0, 0.2);
  EXPECT_EQ(policy.frameQuality(2.0, 0.2), std::nullopt);
}

}  // namespace
}  // namespace sw::tools
