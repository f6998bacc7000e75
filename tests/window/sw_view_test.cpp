// sw-view end to end on a private Xvfb (tools/sw-view/README.md): a scripted run
// (--session S --screenshot out.png --frames N --hide-ui) against sw-render --session S of
// the same view. The oracle is sw-render, which shares the renderer but not the window path
// (the window draws the image's bytes with glDrawPixels and the screenshot reads the
// framebuffer back with glReadPixels): the two must agree in every rgb byte, since sw-view
// renders with the same CPU warp and the window shows the PNG's bytes pixel for pixel; any
// flip, shift, scaling, stale frame or coarse quality would differ. Side-by-side stereo is
// compared with sw-render's off-axis views of the two eyes worked out by hand. And the error
// of a missing X display: one line, exit status 1, no screenshot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "window_test_support.h"

namespace sw::test::display {
namespace {

using window::PrivateX;
namespace fs = std::filesystem;

// How far the rgb of `part` placed at x offset `ox` in `whole` is from `part`: pixels that
// differ at all, and the largest difference in 8-bit levels.
struct RgbDifference {
  int pixels = 0;
  int maxLevels = 0;
};

RgbDifference rgbDifference(const Image8& whole, int ox, const Image8& part) {
  RgbDifference d;
  for (int y = 0; y < part.height; ++y)
    for (int x = 0; x < part.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(whole.at(ox + x, y)[c] - part.at(x, y)[c]));
      d.pixels += worst > 0 ? 1 : 0;
      d.maxLevels = std::max(d.maxLevels, worst);
    }
  return d;
}

nlohmann::json engineSession() {
  return {{"shearwall_session", 1},
          {"volume", kEngineVolume},
          {"image", {{"width", 96}, {"height", 72}}},
          {"camera",
           {{"projection", "perspective"},
            {"eye", {1.2, 0.8, 1.9}},
            {"center", {0.03, -0.02, 0.0}},
            {"up", {0.0, 1.0, 0.1}},
            {"fovy_deg", 33.0}}},
          {"transfer_function", kEngineTf},
          {"render", {{"quality", 1.5}, {"background", {0.1, 0.15, 0.2}}}}};
}

std::string writeSession(const ScratchDir& scratch, const std::string& name,
                         const nlohmann::json& session) {
  const std::string path = scratch.file(name);
  writeText(path, session.dump(2));
  return path;
}

// sw-view's scripted screenshot of `session`, hiding the panels.
Image8 viewScreenshot(const ScratchDir& scratch, const std::string& session,
                      const std::string& extra = "") {
  const std::string out = scratch.file("view.png");
  const ToolRun run = runTool(
      scratch, "view", tool("sw-view"),
      "--session '" + session + "' --screenshot '" + out + "' --frames 3 --hide-ui " + extra, 60);
  EXPECT_EQ(run.status, 0) << describe(run);
  return readPng8(out);
}

Image8 renderImage(const ScratchDir& scratch, const std::string& args) {
  const std::string out = scratch.file("render.png");
  const ToolRun run =
      runTool(scratch, "render", tool("sw-render"), args + " --out '" + out + "'", 60);
  EXPECT_EQ(run.status, 0) << describe(run);
  return readPng8(out);
}

TEST(SwView, ScriptedScreenshotEqualsSwRenderOfTheSameSession) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  nlohmann::json session = engineSession();
  for (const char* projection : {"perspective", "parallel"}) {
    session["camera"]["projection"] = projection;
    session["camera"]["ortho_height"] = 1.3;
    const std::string path = writeSession(scratch, std::string(projection) + ".json", session);
    const Image8 shown = viewScreenshot(scratch, path);
    const Image8 rendered = renderImage(scratch, "--session '" + path + "'");
    ASSERT_EQ(shown.width, 96) << projection;
    ASSERT_EQ(shown.height, 72) << projection;
    const RgbDifference d = rgbDifference(shown, 0, rendered);
    EXPECT_EQ(d.pixels, 0) << projection << ": up to " << d.maxLevels << " levels";
  }
}

TEST(SwView, ASessionSavedBySwViewRendersTheSameInSwRender) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  const std::string saved = scratch.file("saved.json");
  const std::string out = scratch.file("view.png");
  const ToolRun run = runTool(scratch, "view", tool("sw-view"),
                              std::string("--volume ") + kEngineVolume + " --tf '" + kEngineTf +
                                  "' --size 80x60 --quality 0.75 --interp nearest --screenshot '" +
                                  out + "' --save-session '" + saved + "' --frames 2 --hide-ui",
                              60);
  ASSERT_EQ(run.status, 0) << describe(run);
  const Image8 rendered = renderImage(scratch, "--session '" + saved + "'");
  const RgbDifference d = rgbDifference(readPng8(out), 0, rendered);
  EXPECT_EQ(rendered.width, 80);
  EXPECT_EQ(d.pixels, 0) << "up to " << d.maxLevels << " levels";
}

// Side-by-side: the left half is the left eye, the right half the right eye. The eyes' views
// by hand (common/stereo_cameras.h): eye (0, 0, 2) looking at the origin with a half-height
// of 0.5 at distance 2 (fovy = 2 atan(1/4)), 64x48 per eye (aspect 4/3): the screen is
// z = 0, x in [-2/3, 2/3], y in [-1/2, 1/2], the eyes at x = -+0.05. fovy's degrees round
// the screen's corners in their last bits, which may move a sample across an 8-bit rounding
// boundary: at most one level, in at most 1% of the pixels (on the development machine the
// halves came out exact); a swap of the eyes or a wrong frustum differs far more.
TEST(SwView, SideBySideHalvesAreTheTwoEyesOffAxisViews) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  nlohmann::json session = engineSession();
  session["image"] = {{"width", 64}, {"height", 48}};
  session["camera"] = {{"eye", {0.0, 0.0, 2.0}},
                       {"center", {0.0, 0.0, 0.0}},
                       {"up", {0.0, 1.0, 0.0}},
                       {"fovy_deg", 2.0 * std::atan(0.25) * 180.0 / M_PI}};
  session["stereo"] = {{"mode", "side-by-side"}, {"eye_separation", 0.1}};
  const std::string path = writeSession(scratch, "sbs.json", session);
  const Image8 shown = viewScreenshot(scratch, path);
  ASSERT_EQ(shown.width, 128);
  const std::string screen =
      " --screen -0.6666666666666666,-0.5,0:0.6666666666666666,-0.5,0:"
      "-0.6666666666666666,0.5,0 --size 64x48";
  const std::string common = std::string("--volume ") + kEngineVolume + " --tf '" + kEngineTf +
                             "' --quality 1.5 --background 0.1,0.15,0.2" + screen;
  const Image8 left = renderImage(scratch, common + " --eye -0.05,0,2");
  const Image8 right = renderImage(scratch, common + " --eye 0.05,0,2");
  ASSERT_NE(left, right) << "the eyes must differ for the test to see a swap";
  for (const auto& [half, eye, name] :
       {std::tuple{0, &left, "left"}, std::tuple{64, &right, "right"}}) {
    const RgbDifference d = rgbDifference(shown, half, *eye);
    EXPECT_LE(d.maxLevels, 1) << name;
    EXPECT_LE(d.pixels, 64 * 48 / 100) << name;
  }
}

TEST(SwView, AMissingDisplayIsOneClearError) {
  ScratchDir scratch;
  const std::string out = scratch.file("view.png");
  const ToolRun run = runTool(scratch, "nodisplay", "env -u DISPLAY " + tool("sw-view"),
                              std::string("--volume ") + kEngineVolume +
                                  " --size 32x24 --screenshot '" + out + "' --frames 1",
                              60);
  EXPECT_EQ(run.status, 1) << describe(run);
  EXPECT_NE(run.err.find("sw-view: window 'sw-view': cannot open the X display (DISPLAY is not "
                         "set)"),
            std::string::npos)
      << describe(run);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << describe(run);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace sw::test::display
