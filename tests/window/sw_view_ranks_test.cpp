// sw-view on compositor ranks and in quad-buffer stereo (tools/sw-view/README.md), on a private
// Xvfb.
//
// Ranks: `sw-view --launch local 2 --session S --screenshot out.png --frames N` against
// `sw-render --session S`. Oracle and tolerance as for the local threads
// (sw_view_test.cpp): every rgb byte equal. The ranks composite each intermediate scanline
// exactly as one process does (distributed equals serial, tests/egl/display_ranks_test.cpp),
// the codec (rle-window, float32) is lossless, and sw-view warps the decoded images with
// sw-render's CPU warp, so any difference -- a row dropped at a section boundary, a parameter
// that did not travel, a stale or coarse frame -- is a bug. The same through --connect to a
// group of 3 ranks that listens (an odd count, which catches partition bugs), with a setting
// changed from the default (nearest interpolation) that must travel. A bad --connect address
// is one line and exit status 1, before any window opens. Pre-integration, slice samples and
// per-frame opacity correction travel too (protocol 4), and must give sw-render's image.
//
// Quad-buffer: Xvfb's Mesa offers no GL_STEREO visual, so asking for quad-buffer (flag or
// session) must be the one line that says so and names the fix, with no screenshot written.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "process/child_process.h"
#include "sw-view/rank_settings.h"
#include "window_test_support.h"

namespace sw::test::display {
namespace {

using window::PrivateX;
namespace fs = std::filesystem;

// A token for --connect: the group never sees it (nothing listens), but sw-view must have one.
constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

nlohmann::json engineSession() {
  return {{"shearwall_session", 1},
          {"volume", kEngineVolume},
          {"image", {{"width", 96}, {"height", 72}}},
          {"camera",
           {{"eye", {1.2, 0.8, 1.9}},
            {"center", {0.03, -0.02, 0.0}},
            {"up", {0.0, 1.0, 0.1}},
            {"fovy_deg", 33.0}}},
          {"transfer_function", kEngineTf},
          {"render", {{"quality", 1.5}, {"background", {0.1, 0.15, 0.2}}}}};
}

// Pixels whose rgb differs at all between two images of one size.
int differingRgbPixels(const Image8& a, const Image8& b) {
  int pixels = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (a.at(x, y)[c] != b.at(x, y)[c]) {
          ++pixels;
          break;
        }
  return pixels;
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// sw-view's screenshot of `session` with `ranks` (the flags), against sw-render's image.
void expectScreenshotEqualsSwRender(const ScratchDir& scratch, const nlohmann::json& session,
                                    const std::string& ranks, const std::string& env = "") {
  const std::string path = scratch.file("session.json");
  writeText(path, session.dump(2));
  const std::string shot = scratch.file("view.png");
  const ToolRun view = runTool(
      scratch, "view", env + tool("sw-view"),
      ranks + " --session '" + path + "' --screenshot '" + shot + "' --frames 3 --hide-ui", 90);
  ASSERT_EQ(view.status, 0) << describe(view);
  const std::string rendered = scratch.file("render.png");
  const ToolRun render = runTool(scratch, "render", tool("sw-render"),
                                 "--session '" + path + "' --out '" + rendered + "'", 60);
  ASSERT_EQ(render.status, 0) << describe(render);
  const Image8 shown = readPng8(shot);
  const Image8 expected = readPng8(rendered);
  ASSERT_EQ(shown.width, expected.width);
  ASSERT_EQ(shown.height, expected.height);
  ASSERT_GT(coveredPixels(expected), 500) << "the view must show the volume to test anything";
  EXPECT_EQ(differingRgbPixels(shown, expected), 0);
}

TEST(SwViewRanks, LaunchedRanksScreenshotEqualsSwRenderOfTheSameSession) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  expectScreenshotEqualsSwRender(scratch, engineSession(), "--launch local 2");
}

TEST(SwViewRanks, ConnectedGroupScreenshotEqualsSwRenderOfTheSameSession) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  fs::create_directory(scratch.file("ompi"));
  process::ChildOptions group;
  group.argv = {"mpirun",           "--oversubscribe",     "-np",      "3",          "-x",
                "SW_SESSION_TOKEN", tool("sw-compositor"), "--listen", "127.0.0.1:0"};
  group.env = {std::string("SW_SESSION_TOKEN=") + kToken, "OMPI_ALLOW_RUN_AS_ROOT=1",
               "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
               "OMPI_MCA_orte_tmpdir_base=" + scratch.file("ompi")};
  group.pipeStdout = true;
  group.stderrPath = scratch.file("group.log");
  process::ChildProcess mpirun(group);
  const std::optional<std::string> line = mpirun.readLine(60.0);
  ASSERT_TRUE(line) << "the group did not say where it listens: "
                    << process::lastLogLine(group.stderrPath);
  const std::string prefix = "sw-compositor: group 0 listening on ";
  ASSERT_EQ(line->rfind(prefix, 0), 0u) << *line;
  nlohmann::json session = engineSession();
  session["render"]["interpolation"] = "nearest";
  expectScreenshotEqualsSwRender(scratch, session, "--connect " + line->substr(prefix.size()),
                                 std::string("env SW_SESSION_TOKEN=") + kToken + " ");
  // sw-view said bye: the group exits by itself.
  EXPECT_EQ(mpirun.stop(30.0), std::optional<int>(0));
}

// Pre-integration with three sub-slabs and per-frame opacity correction, the settings that
// did not travel before protocol 4: the ranks must composite them as sw-render does, every
// rgb byte (the oracle above). Not vacuous: sw-render's image of the same session with post
// classification differs (checked here), so ranks that ignored either would fail.
TEST(SwViewRanks, LaunchedRanksCompositePreIntegrationAsSwRenderDoes) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  nlohmann::json session = engineSession();
  session["render"]["classification"] = "preintegrated";
  session["render"]["slice_samples"] = 3;
  session["render"]["opacity_correction"] = "frame";
  expectScreenshotEqualsSwRender(scratch, session, "--launch local 2");
  nlohmann::json post = session;
  post["render"]["classification"] = "post";
  post["render"]["slice_samples"] = 0;
  const std::string postPath = scratch.file("post.json");
  writeText(postPath, post.dump(2));
  const std::string postPng = scratch.file("post.png");
  const ToolRun render = runTool(scratch, "render-post", tool("sw-render"),
                                 "--session '" + postPath + "' --out '" + postPng + "'", 60);
  ASSERT_EQ(render.status, 0) << describe(render);
  EXPECT_GT(differingRgbPixels(readPng8(postPng), readPng8(scratch.file("render.png"))), 100)
      << "pre-integration must change this view for the test to see it travel";
}

// Everything the View panel sets travels: quality is the frame's, and a stereo frame keeps
// both eyes' requests in flight. Oracle: the choices themselves.
TEST(SwViewRanks, EverySettingTravels) {
  tools::RenderChoices render;
  render.classification = compositor::Classification::kPreIntegrated;
  render.sliceSamples = 4;
  render.opacityCorrection = compositor::OpacityCorrection::kPerFrame;
  render.luminance = false;
  render.interpolation = compositor::Interpolation::kNearest;
  const net::RenderParameters p = tools::rankParameters(render, 0.5, 2);
  EXPECT_EQ(p.quality, 0.5);
  EXPECT_EQ(p.classification, compositor::Classification::kPreIntegrated);
  EXPECT_EQ(p.sliceSamples, 4);
  EXPECT_EQ(p.opacityCorrection, compositor::OpacityCorrection::kPerFrame);
  EXPECT_FALSE(p.luminance);
  EXPECT_EQ(p.interpolation, compositor::Interpolation::kNearest);
  EXPECT_EQ(p.transferFunction, render.transferFunction.text());
  EXPECT_EQ(p.pipelineDepth, 2);
}

TEST(SwViewRanks, ABadConnectAddressIsOneClearError) {
  ScratchDir scratch;
  const std::string shot = scratch.file("view.png");
  const std::string common = std::string("--volume ") + kEngineVolume +
                             " --size 32x24 --frames 1 --screenshot '" + shot + "' --connect ";
  // Port 1 on loopback: nothing listens there, so the connection is refused.
  const ToolRun refused = runTool(
      scratch, "refused", std::string("env SW_SESSION_TOKEN=") + kToken + " " + tool("sw-view"),
      common + "127.0.0.1:1", 60);
  EXPECT_EQ(refused.status, 1) << describe(refused);
  EXPECT_EQ(refused.err.rfind("sw-view: --connect 127.0.0.1:1: ", 0), 0u) << describe(refused);
  EXPECT_NE(refused.err.find("sw-compositor --listen 127.0.0.1:1"), std::string::npos)
      << describe(refused);
  EXPECT_EQ(lines(refused.err), 1) << describe(refused);

  const ToolRun malformed = runTool(scratch, "malformed", tool("sw-view"), common + "nohost", 60);
  EXPECT_EQ(malformed.status, 1) << describe(malformed);
  EXPECT_NE(malformed.err.find("sw-view: --connect: 'nohost' is not HOST:PORT"), std::string::npos)
      << describe(malformed);
  EXPECT_EQ(lines(malformed.err), 1) << describe(malformed);
  EXPECT_FALSE(fs::exists(shot));
}

TEST(SwViewStereo, QuadBufferWithoutAStereoVisualIsOneClearError) {
  PrivateX x(1024, 768);
  ScratchDir scratch;
  nlohmann::json quad = engineSession();
  quad["stereo"] = {{"mode", "quad-buffer"}};
  const std::string session = scratch.file("quad.json");
  writeText(session, quad.dump(2));
  const std::string shot = scratch.file("view.png");
  const std::string tail = " --screenshot '" + shot + "' --frames 1";
  for (const std::string& args :
       {std::string("--volume ") + kEngineVolume + " --size 32x24 --stereo quad-buffer",
        "--session '" + session + "'"}) {
    SCOPED_TRACE(args);
    const ToolRun run = runTool(scratch, "quad", tool("sw-view"), args + tail, 60);
    EXPECT_EQ(run.status, 1) << describe(run);
    EXPECT_EQ(run.err.rfind("sw-view: window 'sw-view': quad-buffer stereo needs a GL_STEREO "
                            "visual, and the GL driver of monitor",
                            0),
              0u)
        << describe(run);
    EXPECT_NE(run.err.find("side-by-side"), std::string::npos) << describe(run);
    EXPECT_EQ(lines(run.err), 1) << describe(run);
    EXPECT_FALSE(fs::exists(shot));
  }
}

}  // namespace
}  // namespace sw::test::display
