// A whole installation against single views: `sw-display --launch local` on the 8-pipe CAVE
// and the 8-pipe powerwall gives, for every pipe, the image that `sw-render` renders for the
// same volume, TF and that pipe's off-axis view (the view the check report prints, with the
// size --pipe-size sets).
//
// Oracle: sw-render with its default renderer runs the same shear-warp code as the
// compositors; the remote path sends the intermediate images losslessly (rle-window, float32),
// so the pipe's image differs from sw-render's only by its warp:
//  - --warp cpu is compositor::warpPlanToScreen, the code sw-render warps with: the PNGs must
//    be equal byte for byte after decoding (every 8-bit channel of every pixel), background
//    colour included;
//  - --warp gl evaluates the same inverse warp in a float shader instead of double. Its
//    sample positions are off by float rounding (at most ~1e-3 intermediate pixels below
//    2048 px, tests/egl/gl_warp_test.cpp), which moves a channel by at most ~1e-3 and so its
//    8-bit value by at most one step (a value near a rounding boundary). The test accepts one
//    step everywhere except a budget of 0.1% of a pipe's pixels: rays within float rounding
//    of a boundary between two parts of a multi-part view plan may take the neighbouring
//    part, the same ray resampled along another axis (gl_warp_test's seam budget).
//    Measured (llvmpipe, 128x128): max difference 1 step on 1 pixel of 16384 in 2 of the
//    8 powerwall pipes, 0 on the CAVE; no pixel over the step.
// The display writes its PNGs with --png-alpha, so they keep alpha = accumulated opacity as
// sw-render's do (by default they are opaque, for people) and compare channel for channel.
// Pipes the display culls (the check report's test uses the unit cube, the display the
// volume's own box, so a pipe can be "sees_volume" and still culled) must show the
// background, and sw-render must draw nothing there either: culling may not change a pixel.
// A pipe whose screen does not see even the unit cube must be culled.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "reference/image_metrics.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

constexpr int kSize = 128;
constexpr double kGlBudget = 0.001;  // fraction of a pipe's pixels allowed over one step
constexpr int kGlStep = 1;           // 8-bit steps

bool requireEgl() {
  const char* value = std::getenv("SW_REQUIRE_EGL");
  return value != nullptr && std::strcmp(value, "1") == 0;
}

struct PipeDifference {
  int maxDifference = 0;  // largest 8-bit channel difference
  int64_t differing = 0;  // pixels with any channel different
  int64_t overStep = 0;   // pixels with a channel more than kGlStep apart
};

PipeDifference difference(const Image8& a, const Image8& b) {
  PipeDifference d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(a.at(x, y)[c] - b.at(x, y)[c]));
      d.maxDifference = std::max(d.maxDifference, worst);
      d.differing += worst > 0 ? 1 : 0;
      d.overStep += worst > kGlStep ? 1 : 0;
    }
  return d;
}

bool isBackground(const Image8& image, const uint8_t (&background)[3]) {
  for (size_t i = 0; i < image.rgba.size(); i += 4)
    if (image.rgba[i] != background[0] || image.rgba[i + 1] != background[1] ||
        image.rgba[i + 2] != background[2] || image.rgba[i + 3] != 0)
      return false;
  return true;
}

enum class Warp { kGl, kCpu };

class DisplayMatchesSwRender : public ::testing::TestWithParam<const char*> {
 protected:
  void run(Warp warp, const std::string& background) {
    const ScratchDir scratch;
    const std::string config = shippedConfig(GetParam());
    const nlohmann::json check = checkJson(scratch, config);
    const std::string out = scratch.file("out");
    const std::string stats = scratch.file("stats.json");
    const std::string common = std::string("--volume ") + kEngineVolume + " --tf '" + kEngineTf +
                               "' --background " + background;
    const ToolRun display =
        runTool(scratch, "display", tool("sw-display"),
                "--config '" + config + "' " + common + " --launch local --frames 1 --path fixed" +
                    " --pipe-size " + std::to_string(kSize) + "x" + std::to_string(kSize) +
                    " --warp " + (warp == Warp::kGl ? "gl" : "cpu") + " --png-alpha --out '" + out +
                    "' --stats '" + stats + "'",
                120);
    ASSERT_EQ(display.status, 0) << describe(display);
    std::printf("  sw-display %s, --warp %s: %.1f s\n", GetParam(),
                warp == Warp::kGl ? "gl" : "cpu", display.seconds);
    if (warp == Warp::kGl && display.out.find("warp on GL") == std::string::npos) {
      if (requireEgl()) FAIL() << "SW_REQUIRE_EGL=1 but no pipe warps on GL\n" << display.out;
      GTEST_SKIP() << "no EGL context for the GL warp:\n" << display.out;
    }
    if (warp == Warp::kGl) {
      // Every pipe on GL: a pipe that fell back would compare the CPU warp and prove nothing.
      size_t onGl = 0;
      for (size_t at = display.out.find("warp on GL"); at != std::string::npos;
           at = display.out.find("warp on GL", at + 1))
        ++onGl;
      EXPECT_EQ(onGl, check.at("pipes").size()) << display.out;
    } else {
      EXPECT_EQ(display.out.find("warp on GL"), std::string::npos) << display.out;
    }

    const nlohmann::json frame = nlohmann::json::parse(readText(stats)).at("per_frame").at(0);
    std::map<std::string, std::string> status;
    for (const nlohmann::json& p : frame.at("pipes"))
      status[p.at("pipe").get<std::string>()] = p.at("status").get<std::string>();

    double bg[3] = {0.0, 0.0, 0.0};
    ASSERT_EQ(std::sscanf(background.c_str(), "%lf,%lf,%lf", &bg[0], &bg[1], &bg[2]), 3);
    const uint8_t background8[3] = {quantize8(bg[0]), quantize8(bg[1]), quantize8(bg[2])};
    int drawnPipes = 0;
    for (const nlohmann::json& pipe : check.at("pipes")) {
      const std::string name = pipe.at("pipe").get<std::string>();
      SCOPED_TRACE(name);
      const std::string reference = scratch.file("sw-render-" + name + ".png");
      const ToolRun render = runTool(
          scratch, "render-" + name, tool("sw-render"),
          common + " " + swRenderView(pipe, kSize, kSize) + " --out '" + reference + "'", 60);
      ASSERT_EQ(render.status, 0) << describe(render);
      const Image8 expected = readPng8(reference);
      const Image8 actual = readPng8(out + "/" + pipe.at("file").get<std::string>());
      ASSERT_EQ(actual.width, kSize);
      ASSERT_EQ(actual.height, kSize);
      ASSERT_EQ(expected.width, kSize);
      ASSERT_EQ(expected.height, kSize);

      const std::string& s = status[name];
      EXPECT_TRUE(s == "fresh" || s == "culled") << s;
      if (!pipe.at("sees_volume").get<bool>()) {
        EXPECT_EQ(s, "culled");
      }
      if (s == "culled") {
        EXPECT_TRUE(isBackground(actual, background8));
        EXPECT_TRUE(isBackground(expected, background8)) << "culled, but sw-render draws here";
      }
      drawnPipes += coveredPixels(expected) > 500 ? 1 : 0;

      const PipeDifference d = difference(actual, expected);
      const reference::ImageComparison metrics = reference::compareImages(
          readPng(out + "/" + pipe.at("file").get<std::string>()), readPng(reference));
      std::printf(
          "  %-16s %-6s covered %5lld px: max 8-bit difference %d, %lld px differ, %lld over %d "
          "step, masked PSNR %.1f dB\n",
          name.c_str(), s.c_str(), static_cast<long long>(coveredPixels(expected)), d.maxDifference,
          static_cast<long long>(d.differing), static_cast<long long>(d.overStep), kGlStep,
          metrics.psnrMasked);
      if (warp == Warp::kCpu) {
        EXPECT_TRUE(actual == expected)
            << "--warp cpu must equal sw-render bit for bit: max difference " << d.maxDifference
            << ", " << d.differing << " px differ";
      } else {
        EXPECT_LE(static_cast<double>(d.overStep), kGlBudget * kSize * kSize)
            << "max difference " << d.maxDifference;
      }
    }
    // Not vacuous: the volume shows on several pipes (CAVE: front and floor, both eyes;
    // powerwall: every tile).
    EXPECT_GE(drawnPipes, 4);
  }
};

TEST_P(DisplayMatchesSwRender, GlWarpWithinOneStep) { run(Warp::kGl, "0,0,0"); }

// A background colour as well: the CPU warp and sw-render must blend it identically.
TEST_P(DisplayMatchesSwRender, CpuWarpBitForBit) { run(Warp::kCpu, "0.1,0.2,0.3"); }

std::string configTestName(const ::testing::TestParamInfo<const char*>& config) {
  std::string name = config.param;
  name = name.substr(0, name.find('.'));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Installations, DisplayMatchesSwRender,
                         ::testing::Values("cave-4wall-stereo.toml", "powerwall-2x2-stereo.toml"),
                         configTestName);

}  // namespace
}  // namespace sw::test::display
