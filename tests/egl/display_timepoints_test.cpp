// sw-display --timepoint-step N on a 4-D series (tools/sw-display/timepoint_series.h): every
// timepoint is uploaded once into its own compositor slot and frame f shows timepoint
// (f / N) mod T.
//
// Oracle: the single-view renderer. The series is a 16x16x8 x 3 NRRD written here, each
// timepoint a bright slab at a different x, so the three timepoints' images differ (checked,
// so that a display showing timepoint 0 throughout cannot pass). For each frame f the pipe's
// PNG must equal `sw-render --timepoint (f / N) mod 3` of the pipe's own view (the check
// report's sw_render_view at --pipe-size), byte for byte: with --warp cpu the pipe warps with
// compositor::warpPlanToScreen, sw-render's own warp, and the images travel losslessly
// (rle-window, float32), the oracle and zero tolerance of display_cave_test's
// DisplayMatchesSwRender.CpuWarpBitForBit. Both keep alpha (--png-alpha).
// Oracle for the refusals (docs/architecture.md "Errors"): a bad step, a volume that is no
// series, and a series over the memory budget are each one "sw-display: --timepoint-step: ..."
// line on stderr, exit status 1, raised before any compositor starts (no log under --out).

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64, kHeight = 48;
constexpr int kTimepoints = 3;
const std::string kConfig = shippedConfig("desktop-mono.toml");
const std::string kTf = "0:0:0:0:0,0.5:0:0:0:0,1:1:0.8:0.4:0.8";

// 16x16x8 uint8 per timepoint: background 20 (transparent under kTf), a slab two voxels
// thick at x = 4 + 4t of value 255.
std::string writeSeries(const ScratchDir& scratch) {
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 16 16 8 3\n"
      "kinds: domain domain domain list\nencoding: raw\n\n";
  std::vector<uint8_t> bytes(header.begin(), header.end());
  for (int t = 0; t < kTimepoints; ++t)
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) bytes.push_back(x >= 4 + 4 * t && x < 6 + 4 * t ? 255 : 20);
  const std::string path = scratch.file("series.nrrd");
  writeBytes(path, bytes);
  return path;
}

std::string frameFile(int f, const std::string& checkFile) {
  char folder[16];
  std::snprintf(folder, sizeof folder, "f%04d", f);
  return std::string(folder) + checkFile.substr(checkFile.find('/'));
}

void expectOneLineError(const ToolRun& run, const std::string& needle) {
  EXPECT_EQ(run.status, 1) << describe(run);
  EXPECT_EQ(run.out, "") << describe(run);
  EXPECT_EQ(run.err.rfind("sw-display: --timepoint-step: ", 0), 0u) << describe(run);
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << describe(run);
  EXPECT_NE(run.err.find(needle), std::string::npos) << describe(run);
}

// Runs the display with step `step` for `frames` frames and compares every frame with
// sw-render of its timepoint.
void expectFramesShowTimepoints(int step, int frames) {
  const ScratchDir scratch;
  const std::string series = writeSeries(scratch);
  const nlohmann::json pipe = checkJson(scratch, kConfig).at("pipes").at(0);
  const std::string out = scratch.file("out");
  const std::string common = "--volume '" + series + "' --tf '" + kTf + "'";
  const ToolRun display =
      runTool(scratch, "display", tool("sw-display"),
              "--config '" + kConfig + "' " + common +
                  " --launch local --path fixed --timepoint-step " + std::to_string(step) +
                  " --frames " + std::to_string(frames) + " --pipe-size " + std::to_string(kWidth) +
                  "x" + std::to_string(kHeight) + " --warp cpu --png-alpha --out '" + out + "'",
              120);
  ASSERT_EQ(display.status, 0) << describe(display);
  EXPECT_NE(display.out.find("3 timepoints, each for " + std::to_string(step)), std::string::npos)
      << display.out;

  std::vector<Image8> expected;
  for (int t = 0; t < kTimepoints; ++t) {
    const std::string reference = scratch.file("sw-render-" + std::to_string(t) + ".png");
    const ToolRun render =
        runTool(scratch, "render-" + std::to_string(t), tool("sw-render"),
                common + " --timepoint " + std::to_string(t) + " " +
                    swRenderView(pipe, kWidth, kHeight) + " --out '" + reference + "'",
                60);
    ASSERT_EQ(render.status, 0) << describe(render);
    expected.push_back(readPng8(reference));
    EXPECT_GT(coveredPixels(expected.back()), 50) << "timepoint " << t << " draws nothing";
  }
  // Not vacuous: a frame can match only its own timepoint.
  EXPECT_FALSE(expected[0] == expected[1]);
  EXPECT_FALSE(expected[1] == expected[2]);
  EXPECT_FALSE(expected[0] == expected[2]);

  const std::string file = pipe.at("file").get<std::string>();
  for (int f = 0; f < frames; ++f) {
    const int t = (f / step) % kTimepoints;
    const Image8 actual = readPng8(out + "/" + frameFile(f, file));
    EXPECT_TRUE(actual == expected[static_cast<size_t>(t)])
        << "frame " << f << " should show timepoint " << t << " bit for bit";
  }
}

TEST(DisplayTimepoints, EachFrameShowsTheNextTimepoint) { expectFramesShowTimepoints(1, 4); }

TEST(DisplayTimepoints, EachTimepointHoldsForStepFrames) { expectFramesShowTimepoints(2, 7); }

TEST(DisplayTimepoints, RefusesAStepBelowOne) {
  const ScratchDir scratch;
  const std::string out = scratch.file("out");
  const ToolRun run = runTool(scratch, "display", tool("sw-display"),
                              "--config '" + kConfig + "' --volume '" + writeSeries(scratch) +
                                  "' --launch local --timepoint-step 0 --out '" + out + "'",
                              60);
  expectOneLineError(run, "0 is not a number of frames");
  EXPECT_FALSE(fs::exists(out));
}

TEST(DisplayTimepoints, RefusesAVolumeThatIsNoSeries) {
  const ScratchDir scratch;
  const std::string out = scratch.file("out");
  const ToolRun run = runTool(scratch, "display", tool("sw-display"),
                              "--config '" + kConfig +
                                  "' --volume synthetic:sphere:16x16x8 --launch local "
                                  "--timepoint-step 1 --out '" +
                                  out + "'",
                              60);
  expectOneLineError(run, "is not a 4-D series");
  EXPECT_FALSE(fs::exists(out));
}

// 0.0001 GiB (104.9 KiB) holds one timepoint (2 KiB) and its classified copies (37.8 KiB at
// most), not three: the series is refused, the single timepoint runs.
TEST(DisplayTimepoints, RefusesASeriesOverTheMemoryBudget) {
  const ScratchDir scratch;
  const std::string series = writeSeries(scratch);
  const std::string out = scratch.file("out");
  const std::string args = "--config '" + kConfig + "' --volume '" + series +
                           "' --launch local --frames 1 --pipe-size 32x24 --memory-budget 0.0001";
  const ToolRun refused = runTool(scratch, "refused", tool("sw-display"),
                                  args + " --timepoint-step 1 --out '" + out + "'", 60);
  expectOneLineError(refused, "more than the memory budget of 104.9 KiB");
  EXPECT_NE(refused.err.find("all 3 timepoints"), std::string::npos) << describe(refused);
  EXPECT_FALSE(fs::exists(out));
  const ToolRun one = runTool(scratch, "one", tool("sw-display"), args + " --timepoint 2", 60);
  EXPECT_EQ(one.status, 0) << describe(one);
}

}  // namespace
}  // namespace sw::test::display
