// sw-display --target-fps against setup (issue 13): a pipe-frame whose request classified a
// new principal axis (PipeReport::setup) took its time classifying, not compositing at its
// quality, so display::DisplayQuality must not teach that pipe's controller its cost, nor take
// the held frame's period for overhead.
//
// Oracle: a twin. Two DisplayQuality run side by side on the same moving poses and the same
// modelled costs (k q^2 ms with k = 1000); in one frame the first one's pipe is fresh with
// setup and 100 s of time, the twin's without setup at the model's cost. From then on both
// must assign the same qualities, exactly. The periods between frames are the test's own
// (microseconds, or a few ms under load), always far below the pipes' modelled seconds, so the
// measured overhead is 0 and the rate correction at its clamp in both: nothing here depends on
// the machine's speed. Fed to the controller, the 100 s frame (clipped to twice the model)
// lowers the next quality by about 10 %, which the test would see.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sw-display/display_quality.h"

namespace sw::display {
namespace {

constexpr double kCostK = 1000.0;  // ms at quality 1

pipes::FrameReport reportAt(double quality, double doneMs, const std::string& setup) {
  pipes::FrameReport report;
  pipes::PipeReport pipe;
  pipe.status = pipes::PipeStatus::kFresh;
  pipe.timings.quality = quality;
  pipe.doneMs = doneMs;
  pipe.setup = setup;
  report.fresh = 1;
  report.setup = setup.empty() ? 0 : 1;
  report.pipes.push_back(pipe);
  return report;
}

TEST(DisplayQualitySetup, ASetupPipeFrameTeachesTheControllerNothing) {
  tools::AdaptiveChoices choices;
  choices.targetFps = 1.0;  // 1000 ms: the modelled costs are around it
  choices.settings.minQuality = 0.25;
  choices.settings.maxQuality = 4.0;
  DisplayQuality withSetup(choices, 1, 1.0), twin(choices, 1, 1.0);
  constexpr int kSetupFrame = 30, kFrames = 40;
  for (int f = 0; f < kFrames; ++f) {
    stereo::PoseSample pose;
    pose.head.positionRoom.x = 0.1 * f;  // moving every frame: the rate's quality
    std::vector<pipes::PipeJob> jobsA(1), jobsB(1);
    withSetup.assign(pose, jobsA);
    twin.assign(pose, jobsB);
    ASSERT_TRUE(jobsA[0].quality && jobsB[0].quality);
    EXPECT_DOUBLE_EQ(*jobsA[0].quality, *jobsB[0].quality)
        << "frame " << f << (f > kSetupFrame ? ": the setup frame changed the quality" : "");
    const double q = *jobsA[0].quality;
    const double modelMs = kCostK * q * q;
    nlohmann::json statsA, statsB;
    withSetup.record(reportAt(q, f == kSetupFrame ? 100000.0 : modelMs,
                              f == kSetupFrame ? "axis x of slot 0" : ""),
                     statsA);
    twin.record(reportAt(*jobsB[0].quality, kCostK * *jobsB[0].quality * *jobsB[0].quality, ""),
                statsB);
  }
}

}  // namespace
}  // namespace sw::display
