// pipes::AxisLedger, the display's record of the principal axes a group has classified.
// Oracle: the axes written into hand-made view plans (one part per axis used); exact.
#include "pipes/axis_ledger.h"

#include <gtest/gtest.h>

namespace sw::pipes {
namespace {

compositor::ViewPlan planOn(std::vector<int> axes) {
  compositor::ViewPlan plan;
  for (int axis : axes) {
    compositor::Factorization f;
    f.principalAxis = axis;
    plan.parts.push_back(f);
  }
  return plan;
}

TEST(AxisLedger, AnAxisIsNewUntilAReplyOnItHasArrivedInItsSlot) {
  AxisLedger ledger;
  EXPECT_EQ(ledger.unbuilt(0, planOn({2})), std::vector<int>{2});
  ledger.built(0, planOn({2}));
  EXPECT_TRUE(ledger.unbuilt(0, planOn({2})).empty());
  // A pyramid split: z is held, x and y are new; each reported once, ascending.
  EXPECT_EQ(ledger.unbuilt(0, planOn({2, 0, 1, 0})), (std::vector<int>{0, 1}));
  // Another timepoint's volume classifies for itself.
  EXPECT_EQ(ledger.unbuilt(3, planOn({2})), std::vector<int>{2});
  ledger.built(3, planOn({2}));
  EXPECT_TRUE(ledger.unbuilt(3, planOn({2})).empty());
}

TEST(AxisLedger, ANewEpochOrConnectionForgetsEveryAxis) {
  AxisLedger ledger;
  ledger.follow(1);
  ledger.built(0, planOn({0, 1}));
  ledger.follow(1);  // the same epoch: nothing changes
  EXPECT_TRUE(ledger.unbuilt(0, planOn({0, 1})).empty());
  ledger.follow(2);  // a new transfer function or volume upload
  EXPECT_EQ(ledger.unbuilt(0, planOn({0, 1})), (std::vector<int>{0, 1}));
  ledger.built(0, planOn({1}));
  ledger.clear();  // a restarted group
  EXPECT_EQ(ledger.unbuilt(0, planOn({1})), std::vector<int>{1});
}

TEST(AxisLedger, AxesTextNamesTheAxesAndTheSlot) {
  EXPECT_EQ(axesText({0}, 0), "axis x of slot 0");
  EXPECT_EQ(axesText({0, 2}, 4), "axes x, z of slot 4");
}

}  // namespace
}  // namespace sw::pipes
