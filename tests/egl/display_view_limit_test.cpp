// A view the compositors refuse costs the pipe that frame, not the pipe (issue 13: before the
// group checked views, `--quality 16` sent an intermediate image the display refused, and the
// pipe was lost for the rest of the run).
//
// A 260x260x2 plate at quality 16, turned by the rotation path (2 degrees a frame about +y):
// seen along z its intermediate image is about 4150x4145 pixels, over the 4096^2 limit
// (compositor/frame_memory.h), so the group answers each of those frames with an error reply;
// past 45 degrees the principal axis is x and the image 32 x 4145, which fits. Oracle: the
// per-frame statuses of --stats: stale with the limit named while the view is too large,
// never lost, and fresh (showing its own frame) once it fits, with exit status 3 (some
// pipe-frame was stale, tools/sw-display/main.cpp). --sync-timeout-ms 10000 so that the
// first frame along x, which classifies the plate for that axis, is not taken for a miss.

#include <gtest/gtest.h>

#include "display_test_support.h"

namespace sw::test::display {
namespace {

TEST(DisplayViewLimit, ARefusedViewLeavesThePipeStaleAndItComesBackFresh) {
  const ScratchDir scratch;
  const std::string stats = scratch.file("stats.json");
  const ToolRun run =
      runTool(scratch, "display", tool("sw-display"),
              "--config " + shippedConfig("desktop-mono.toml") +
                  " --volume synthetic:sphere:260x260x2 --launch local --path rotation --frames 26"
                  " --quality 16 --pipe-size 160x120 --sync-timeout-ms 10000 --stats " +
                  stats,
              180);
  ASSERT_EQ(run.status, 3) << describe(run);
  const nlohmann::json perFrame = nlohmann::json::parse(readText(stats)).at("per_frame");
  ASSERT_EQ(perFrame.size(), 26u);
  int refused = 0, fresh = 0;
  bool freshSeen = false;
  for (size_t f = 0; f < perFrame.size(); ++f) {
    const nlohmann::json& pipe = perFrame[f].at("pipes").at(0);
    const std::string status = pipe.at("status");
    EXPECT_NE(status, "lost") << "frame " << f << "\n" << describe(run);
    if (status == "fresh") {
      freshSeen = true;
      ++fresh;
      EXPECT_EQ(pipe.at("image_frame").get<size_t>(), f);
    } else {
      EXPECT_FALSE(freshSeen) << "frame " << f << " stale after the view fit: " << status;
      ++refused;
    }
  }
  EXPECT_GE(refused, 15) << "the view along z was not refused";
  EXPECT_GE(fresh, 3) << "the pipe never came back\n" << describe(run);
  EXPECT_NE(run.err.find("frame 0: pipe monitor-mono stale: frame 0: intermediate image"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("is over the limit of 16777216 pixels"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace sw::test::display
