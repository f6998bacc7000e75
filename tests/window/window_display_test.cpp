// sw-display with windows, end to end on a private Xvfb: every window's screenshot (what the X
// server shows, --capture-windows) against the offscreen PNGs of the same frame's pipes, which
// the same run writes. Exact with the CPU warp (--warp cpu): the window draws the PNG's bytes
// pixel for pixel (pipes/window_output.h), so any shift, flip, swap of eyes or wrong frame
// differs. And the errors: a missing X display, a monitor that is not there; and an offscreen
// run with no X server at all.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "window_test_support.h"

namespace sw::test::display {
namespace {

using window::PrivateX;
namespace fs = std::filesystem;

// The pixels of `part` inside `whole` at (ox, oy) whose rgb differ.
int rgbMismatches(const Image8& whole, int ox, int oy, const Image8& part) {
  int bad = 0;
  for (int y = 0; y < part.height; ++y)
    for (int x = 0; x < part.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (whole.at(ox + x, oy + y)[c] != part.at(x, y)[c]) {
          ++bad;
          break;
        }
  return bad;
}

std::string runArgs(const std::string& config, const ScratchDir& scratch,
                    const std::string& extra) {
  return "--config '" + config + "' --volume " + kEngineVolume + " --tf '" + kEngineTf +
         "' --launch local --warp cpu --out '" + scratch.file("out") + "' " + extra;
}

TEST(WindowDisplay, DesktopStereoSideBySideShowsBothEyesExactly) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  const ToolRun run = runTool(scratch, "sbs", tool("sw-display"),
                              runArgs(shippedConfig("desktop-stereo-window.toml"), scratch,
                                      "--pipe-size 96x54 --frames 2 --capture-windows --stats '" +
                                          scratch.file("stats.json") + "'"),
                              90);
  ASSERT_EQ(run.status, 0) << describe(run);
  for (const char* frame : {"f0000", "f0001"}) {
    const std::string folder = scratch.file("out") + "/" + frame + "/";
    const Image8 shown = readPng8(folder + "window-desktop.png");
    const Image8 left = readPng8(folder + "monitor-left.png");
    const Image8 right = readPng8(folder + "monitor-right.png");
    ASSERT_EQ(shown.width, 192);
    ASSERT_EQ(shown.height, 54);
    ASSERT_NE(left, right) << "the eyes must differ for the test to see a swap";
    EXPECT_EQ(rgbMismatches(shown, 0, 0, left), 0) << frame;
    EXPECT_EQ(rgbMismatches(shown, 96, 0, right), 0) << frame;
  }
  const nlohmann::json stats = nlohmann::json::parse(readText(scratch.file("stats.json")));
  EXPECT_EQ(stats.at("windows"), 1);
  EXPECT_EQ(stats.at("hardware_swap_group"), "absent");  // Mesa's GLX has no NV swap groups
  EXPECT_GE(stats.at("per_frame").at(1).at("swap_skew_ms").get<double>(), 0.0);
  EXPECT_NE(run.out.find("hardware swap group: absent"), std::string::npos) << run.out;
}

// A 2x2 wall as four mono windows placed in a grid on one Xvfb screen (Xvfb has one monitor).
constexpr const char* kWallConfig = R"(
[observer]
position = [0.0, 1.7, 2.5]
iod = 0
[volume]
centre = [0.0, 1.4, -0.2]
size = 1.0
[[screen]]
name = "wall"
centre = [0.0, 1.4, 0.0]
wall = { rows = 2, cols = 2, bezel = 0.005, tile_size = [1.2, 0.675] }
)";

std::string wallTile(int row, int col, int group) {
  const std::string tile = "wall-r" + std::to_string(row) + "c" + std::to_string(col);
  return "[[window]]\nname = \"" + tile + "\"\nposition = [" + std::to_string(10 + col * 70) +
         ", " + std::to_string(20 + row * 40) + "]\n[[pipe]]\nname = \"" + tile +
         "\"\nscreen = \"" + tile +
         "\"\neye = \"mono\"\nsize = [64, 36]\ngroup = " + std::to_string(group) +
         "\noutput = \"window\"\nwindow = \"" + tile + "\"\n";
}

TEST(WindowDisplay, TwoByTwoWallWindowsEachShowTheirTileExactly) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  const std::string config = scratch.file("wall.toml");
  writeText(config, std::string(kWallConfig) + wallTile(0, 0, 0) + wallTile(0, 1, 1) +
                        wallTile(1, 0, 2) + wallTile(1, 1, 3));
  const ToolRun run = runTool(scratch, "wall", tool("sw-display"),
                              runArgs(config, scratch, "--frames 1 --capture-windows"), 90);
  ASSERT_EQ(run.status, 0) << describe(run);
  const std::string folder = scratch.file("out") + "/f0000/";
  for (const char* tile : {"wall-r0c0", "wall-r0c1", "wall-r1c0", "wall-r1c1"}) {
    const Image8 shown = readPng8(folder + "window-" + tile + ".png");
    const Image8 pipe = readPng8(folder + tile + ".png");
    ASSERT_EQ(shown.width, 64);
    ASSERT_EQ(shown.height, 36);
    EXPECT_EQ(rgbMismatches(shown, 0, 0, pipe), 0) << tile;
  }
}

// One line on stderr, exit status 1, no output folder and no compositor started.
void expectOneLineError(const ToolRun& run, const ScratchDir& scratch, const std::string& what) {
  EXPECT_EQ(run.status, 1) << describe(run);
  EXPECT_NE(run.err.find(what), std::string::npos) << describe(run);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << describe(run);
  EXPECT_FALSE(fs::exists(scratch.file("out")));
}

TEST(WindowDisplay, ShippedPowerwallNamesTheMonitorThatIsNotThere) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  const ToolRun run = runTool(scratch, "wall", tool("sw-display"),
                              runArgs(shippedConfig("powerwall-2x2-window.toml"), scratch, ""), 60);
  expectOneLineError(run, scratch, "window 'wall-r0c0': monitor 'DP-0' not found");
  EXPECT_NE(run.err.find("connected monitors: 0 'screen'"), std::string::npos) << run.err;
}

TEST(WindowDisplay, WindowOutputWithoutAnXServerIsOneClearError) {
  std::string dead;
  {
    PrivateX x(1024, 768);
    dead = x.display();
  }
  ScratchDir scratch;
  const std::string args = runArgs(shippedConfig("desktop-stereo-window.toml"), scratch, "");
  const ToolRun unset = runTool(scratch, "unset", "env -u DISPLAY " + tool("sw-display"), args, 60);
  expectOneLineError(unset, scratch,
                     "window 'desktop': cannot open the X display (DISPLAY is not set)");
  const ToolRun gone =
      runTool(scratch, "dead", "env DISPLAY=" + dead + " " + tool("sw-display"), args, 60);
  expectOneLineError(gone, scratch, "window 'desktop': cannot open the X display '" + dead + "'");
}

TEST(WindowDisplay, OffscreenRunsWithNoXServerAtAll) {
  ScratchDir scratch;
  const ToolRun run = runTool(
      scratch, "offscreen", "env -u DISPLAY " + tool("sw-display"),
      runArgs(shippedConfig("desktop-stereo.toml"), scratch, "--pipe-size 48x27 --frames 1"), 90);
  ASSERT_EQ(run.status, 0) << describe(run);
  EXPECT_TRUE(fs::exists(scratch.file("out") + "/f0000/monitor-left.png"));
  EXPECT_TRUE(fs::exists(scratch.file("out") + "/f0000/monitor-right.png"));
  EXPECT_EQ(run.out.find("hardware swap group"), std::string::npos) << run.out;  // no windows
}

}  // namespace
}  // namespace sw::test::display
