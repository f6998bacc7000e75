// The adaptive quality controller (tools/common/quality_controller.h) against synthetic cost
// models, frame by frame. Oracles: the quality that meets the budget is known in closed form for
// each model (k q^2: sqrt(budget / k); a + b q^2: sqrt((budget - a) / b)); the rules the header
// states (clamps, bounded steps, dead band, coarse at motion, refine when still) are checked as
// stated. Tolerances: the dead band lets the cost settle anywhere within 5 % of the budget, so
// the quality within 2.5 % (half, the cost going as q^2), plus what the noise adds where there
// is noise (said at each test).

#include "common/quality_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sw::tools {
namespace {

// Runs `frames` frames of a controller whose frames cost cost(q) ms, each frame: next (the
// quality to draw), then the measurement of that frame. Returns the qualities drawn.
template <class Cost>
std::vector<double> run(QualityController& c, int frames, double budgetMs, Cost cost,
                        bool moving = true) {
  std::vector<double> drawn;
  for (int f = 0; f < frames; ++f) {
    const double q = c.next(budgetMs, moving);
    drawn.push_back(q);
    c.measured(q, cost(q));
  }
  return drawn;
}

int directionChanges(const std::vector<double>& q, size_t from) {
  int changes = 0, last = 0;
  for (size_t i = from + 1; i < q.size(); ++i) {
    const int d = q[i] > q[i - 1] ? 1 : q[i] < q[i - 1] ? -1 : 0;
    if (d != 0 && last != 0 && d != last) ++changes;
    if (d != 0) last = d;
  }
  return changes;
}

TEST(QualityController, ConvergesToTheQualityThatMeetsAQuadraticCost) {
  // 40 ms at q = 1, budget 20 ms: q* = sqrt(0.5) = 0.7071.
  QualityController c(QualitySettings{}, 1.0);
  const auto q = run(c, 30, 20.0, [](double x) { return 40.0 * x * x; });
  EXPECT_NEAR(q.back(), std::sqrt(0.5), 0.025 * std::sqrt(0.5));
  EXPECT_NEAR(*c.msAtQualityOne(), 40.0, 1e-9);  // a noiseless model is learnt exactly
}

TEST(QualityController, ConvergesWithAFixedCostPerFrame) {
  // a + b q^2 = 10 + 20 q^2 against 30 ms: q* = 1. The model's exponent is wrong here (the
  // cost falls slower than q^2), which costs frames, not accuracy.
  // Here the cost's own exponent at q* is 2 * 20 / 30 = 1.33, so the dead band's 5 % of cost is
  // 3.75 % of quality: the cost is the oracle checked.
  QualityController c(QualitySettings{}, 0.3);
  const auto cost = [](double x) { return 10.0 + 20.0 * x * x; };
  const auto q = run(c, 60, 30.0, cost);
  EXPECT_NEAR(cost(q.back()), 30.0, 0.05 * 30.0);
  EXPECT_NEAR(q.back(), 1.0, 0.0375);
  EXPECT_LE(directionChanges(q, 0), 1);
}

TEST(QualityController, ConvergesWhenTheCostGrowsFasterThanTheModel) {
  // k q^3 (gain 1.5 in the model's log step: the raw update would overshoot every frame);
  // 8 q^3 against 27 ms: q* = 1.5.
  QualityController c(QualitySettings{}, 0.5);
  const auto q = run(c, 60, 27.0, [](double x) { return 8.0 * x * x * x; });
  EXPECT_NEAR(q.back(), 1.5, 0.025 * 1.5);
  EXPECT_LE(directionChanges(q, 20), 0);  // settled: it stays
}

TEST(QualityController, DoesNotOscillateOnANoisyCost) {
  // 40 q^2 ms with +-10 % uniform noise, budget 20 ms. After 30 frames to settle, the
  // quality may move when the smoothed model leaves the dead band, but not back and forth
  // every frame: at most 6 direction changes in 200 frames (a frame-to-frame oscillation would
  // be ~200), and it stays within 10 % of q* = 0.7071 (the dead band's 2.5 % plus the model's
  // smoothed noise, about 2 %, with margin).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(0.9, 1.1);
  QualityController c(QualitySettings{}, 1.0);
  const auto q = run(c, 230, 20.0, [&](double x) { return 40.0 * x * x * noise(random); });
  EXPECT_LE(directionChanges(q, 30), 6);
  for (size_t i = 30; i < q.size(); ++i) EXPECT_NEAR(q[i], std::sqrt(0.5), 0.1 * std::sqrt(0.5));
}

TEST(QualityController, StepsAreBoundedAndDownIsFasterThanUp) {
  QualitySettings s;
  QualityController c(s, 1.0);
  c.measured(1.0, 1000.0);  // 50x over budget: the model wants q = 0.14
  EXPECT_DOUBLE_EQ(c.next(20.0, true), s.maxStepDown);
  QualityController up(s, 0.5);
  up.measured(0.5, 1.0);  // far under budget
  EXPECT_DOUBLE_EQ(up.next(20.0, true), 0.5 * s.maxStepUp);
}

TEST(QualityController, DeadBandKeepsTheQuality) {
  QualityController c(QualitySettings{}, 1.0);
  c.measured(1.0, 20.8);  // 4 % over the budget: inside the 5 % dead band
  EXPECT_EQ(c.next(20.0, true), 1.0);
  c.measured(1.0, 20.8 * 1.25);  // well outside now (the model moves by a third of 25 %)
  EXPECT_LT(c.next(20.0, true), 1.0);
}

TEST(QualityController, ClampsToTheRange) {
  QualitySettings s;
  s.minQuality = 0.5;
  s.maxQuality = 1.5;
  QualityController cheap(s, 4.0);
  EXPECT_EQ(cheap.quality(), 1.5);  // the initial quality is clamped too
  run(cheap, 40, 100.0, [](double x) { return x * x; });
  EXPECT_EQ(cheap.quality(), 1.5);
  QualityController dear(s, 1.0);
  run(dear, 40, 1.0, [](double x) { return 100.0 * x * x; });
  EXPECT_EQ(dear.quality(), 0.5);
}

TEST(QualityController, RefinesWhenStillAndDropsAtOnceWhenMotionStarts) {
  QualitySettings s;
  s.settleFrames = 3;
  QualityController c(s, 1.0);
  const auto cost = [](double x) { return 40.0 * x * x; };
  run(c, 20, 20.0, cost);  // settled near 0.707 while moving
  const double rate = c.quality();
  // Still: the settle frames keep the rate's quality, then it climbs by refineStep a frame.
  const auto still = run(c, 3, 20.0, cost, false);
  for (double q : still) EXPECT_NEAR(q, rate, 0.03);
  EXPECT_FALSE(c.refining());
  double previous = c.quality();
  for (int f = 0; f < 20; ++f) {
    const double q = c.next(20.0, false);
    EXPECT_TRUE(c.refining());
    EXPECT_DOUBLE_EQ(q, std::min(s.maxQuality, previous * s.refineStep));
    c.measured(q, cost(q));
    previous = q;
  }
  EXPECT_EQ(c.quality(), s.maxQuality);
  // Motion again: straight back to the rate's quality, more than maxStepDown below in one frame.
  const double moving = c.next(20.0, true);
  EXPECT_FALSE(c.refining());
  EXPECT_LT(moving, s.maxQuality * s.maxStepDown);
  EXPECT_NEAR(moving, std::sqrt(0.5), 0.05);
}

TEST(QualityController, MissedFramesCountAsOverBudget) {
  QualityController c(QualitySettings{}, 1.0);
  c.missed(1.0, 20.0);  // the first measurement: 2x the budget at q = 1, so q = 1 / sqrt(2)
  EXPECT_NEAR(c.next(20.0, true), std::sqrt(0.5), 1e-12);
}

TEST(QualityController, IgnoresMeaninglessMeasurements) {
  QualityController c(QualitySettings{}, 1.0);
  c.measured(1.0, 0.0);
  c.measured(0.0, 10.0);
  c.measured(1.0, std::nan(""));
  c.measured(1.0, INFINITY);
  EXPECT_FALSE(c.msAtQualityOne());
  EXPECT_EQ(c.next(20.0, true), 1.0);  // nothing measured: nothing to go on
}

TEST(QualityController, OneSlowFrameMovesTheModelByABoundedFactor) {
  QualityController c(QualitySettings{}, 1.0);
  c.measured(1.0, 20.0);
  c.measured(1.0, 2000.0);  // a 100x spike counts as 2x, smoothed by 0.3: k x 2^0.3
  EXPECT_NEAR(*c.msAtQualityOne(), 20.0 * std::pow(2.0, 0.3), 1e-9);
}

}  // namespace
}  // namespace sw::tools
