// sw-display --target-fps (adaptive quality, docs/speed-vs-accuracy.md "Adaptive quality"):
// that it runs, that --stats gives every pipe's quality per frame and the rate, and that the
// quality each pipe asked for is the one its compositors composited at: on the fixed path the
// view is the same every frame, so the reply's planned quality ("plan_quality", the front
// slice's, scaled by the eye's distance) must change by exactly the asked-for quality's ratio
// (to 1e-12 relative: one multiplication and one division in double). No timing is
// tested: which quality the rate calls for depends on the machine. What does not depend on it
// is tested exactly: every quality inside --quality-range, the motion flag of each frame
// (the rotation path turns the volume 2 degrees a frame: every frame after the first moves; the
// fixed path never moves), and the refinement of a still view, which climbs by the
// controller's refineStep (1.25) a frame to the top of the range whatever the frames cost.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "common/quality_controller.h"
#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

nlohmann::json runAdaptive(const ScratchDir& scratch, const std::string& tag,
                           const std::string& args) {
  const std::string stats = scratch.file(tag + ".json");
  const ToolRun run =
      runTool(scratch, tag, tool("sw-display"),
              "--config '" + shippedConfig("desktop-stereo.toml") + "' --volume " + kEngineVolume +
                  " --launch local --warp cpu --pipe-size 64x48 --stats '" + stats + "' " + args,
              120);
  EXPECT_EQ(run.status, 0) << describe(run);
  EXPECT_NE(run.out.find("adaptive quality: target"), std::string::npos) << describe(run);
  return nlohmann::json::parse(readText(stats));
}

TEST(DisplayAdaptive, StatsGiveEachPipesQualityPerFrameInsideTheRange) {
  const ScratchDir scratch;
  const nlohmann::json s = runAdaptive(
      scratch, "rotation", "--frames 6 --path rotation --target-fps 500 --quality-range 0.5:1.5");
  EXPECT_EQ(s.at("adaptive").at("target_fps").get<double>(), 500.0);
  EXPECT_GT(s.at("adaptive").at("achieved_fps").get<double>(), 0.0);
  ASSERT_EQ(s.at("per_frame").size(), 6u);
  for (const nlohmann::json& f : s.at("per_frame")) {
    EXPECT_EQ(f.at("adaptive").at("moving").get<bool>(), f.at("frame").get<int>() > 0);
    ASSERT_EQ(f.at("pipes").size(), 2u);
    for (const nlohmann::json& p : f.at("pipes")) {
      ASSERT_EQ(p.at("status"), "fresh") << f.dump();
      const double q = p.at("quality").get<double>();
      EXPECT_GE(q, 0.5) << f.dump();
      EXPECT_LE(q, 1.5) << f.dump();
    }
  }
  for (const char* pipe : {"monitor-left", "monitor-right"})
    EXPECT_TRUE(s.at("adaptive").at("median_quality").at(pipe).is_number()) << pipe;
}

TEST(DisplayAdaptive, AStillViewRefinesToTheTopOfTheRange) {
  const ScratchDir scratch;
  const nlohmann::json s = runAdaptive(
      scratch, "fixed", "--frames 20 --path fixed --target-fps 500 --quality-range 0.25:2");
  const double step = tools::QualitySettings{}.refineStep;
  std::vector<double> previous, previousPlan;
  int refined = 0;
  for (const nlohmann::json& f : s.at("per_frame")) {
    EXPECT_FALSE(f.at("adaptive").at("moving").get<bool>());
    std::vector<double> now, plan;
    for (const nlohmann::json& p : f.at("pipes")) {
      now.push_back(p.at("quality").get<double>());
      plan.push_back(p.at("plan_quality").get<double>());
    }
    for (size_t p = 0; p < now.size() && !previous.empty(); ++p)
      EXPECT_NEAR(plan[p] / previousPlan[p], now[p] / previous[p], 1e-12) << f.dump();
    if (f.at("adaptive").at("refining").get<bool>()) {
      ++refined;
      for (size_t p = 0; p < now.size() && !previous.empty(); ++p)
        EXPECT_NEAR(now[p], std::min(2.0, previous[p] * step), 1e-9) << f.dump();
    }
    previous = now;
    previousPlan = plan;
  }
  // Five settle frames, then at most ten steps of 1.25 from 0.25 to 2 (1.25^10 > 8).
  EXPECT_GE(refined, 10);
  for (double q : previous) EXPECT_EQ(q, 2.0);
}

TEST(DisplayAdaptive, BadFlagsGiveOneClearLine) {
  const ScratchDir scratch;
  struct Bad {
    const char* name;
    std::string args;
    std::string named;
  };
  for (const Bad& c : std::vector<Bad>{{"zero", "--target-fps 0", "--target-fps"},
                                       {"range", "--target-fps 10 --quality-range 2:1", "LO <= HI"},
                                       {"alone", "--quality-range 0.5:1", "--quality-range"},
                                       {"word", "--target-fps 10 --quality-range 1", "LO:HI"}}) {
    SCOPED_TRACE(c.name);
    const ToolRun run = runTool(scratch, c.name, tool("sw-display"),
                                "--config '" + shippedConfig("desktop-stereo.toml") +
                                    "' --volume " + kEngineVolume + " --launch local " + c.args,
                                60);
    EXPECT_EQ(run.status, 1) << describe(run);
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << describe(run);
    EXPECT_NE(run.err.find(c.named), std::string::npos) << describe(run);
  }
}

}  // namespace
}  // namespace sw::test::display
