// The compositing knobs protocol 4 carries, through the whole display: `sw-display
// --classification preintegrated --slice-samples 3 --opacity-correction frame` on two
// compositor ranks must give the pipe image `sw-render` renders with the same flags for the
// pipe's view, and a session file holding the same settings (render.classification,
// render.slice_samples, render.opacity_correction) must give it too.
//
// Oracle: sw-render with the pipe's sw_render_view (tests/egl/display_cli_test.cpp pins that
// view to the pipe). Tolerance: none, with --warp cpu (the warp sw-render uses) and the
// lossless default codec, as tests/egl/display_orientation_test.cpp: the ranks composite each
// scanline as one process does. Not vacuous: sw-render's post-classified image of the view
// differs, so a group that dropped the settings would fail.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

constexpr int kWidth = 120, kHeight = 68;
constexpr const char* kKnobs =
    "--classification preintegrated --slice-samples 3 --opacity-correction frame";

std::string display(const ScratchDir& scratch, const std::string& config, const std::string& flags,
                    const std::string& tag) {
  const std::string out = scratch.file(tag);
  const ToolRun run = runTool(scratch, tag, tool("sw-display"),
                              "--config '" + config + "' --volume " + kEngineVolume +
                                  " --launch local --ranks-per-pipe 2 --frames 1 --path fixed "
                                  "--pipe-size " +
                                  std::to_string(kWidth) + "x" + std::to_string(kHeight) +
                                  " --warp cpu --png-alpha --out '" + out + "' " + flags,
                              120);
  EXPECT_EQ(run.status, 0) << describe(run);
  return out;
}

TEST(DisplayKnobs, PreIntegratedPipeImagesEqualSwRenderWithTheSameFlags) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-mono.toml");
  const nlohmann::json pipe = checkJson(scratch, config).at("pipes").at(0);
  const std::string view = swRenderView(pipe, kWidth, kHeight);
  const auto render = [&](const std::string& flags, const std::string& tag) {
    const std::string png = scratch.file(tag + ".png");
    const ToolRun run = runTool(scratch, tag, tool("sw-render"),
                                std::string("--volume ") + kEngineVolume + " --tf '" + kEngineTf +
                                    "' " + flags + " " + view + " --out '" + png + "'",
                                60);
    EXPECT_EQ(run.status, 0) << describe(run);
    return readPng8(png);
  };
  const Image8 expected = render(kKnobs, "render-knobs");
  const Image8 post = render("", "render-post");
  EXPECT_GT(coveredPixels(expected), 100) << "the volume must show";
  EXPECT_FALSE(expected == post) << "pre-integration must change this view";

  const std::string file = pipe.at("file").get<std::string>();
  const Image8 byFlags = readPng8(
      display(scratch, config, std::string("--tf '") + kEngineTf + "' " + kKnobs, "flags") + "/" +
      file);
  EXPECT_TRUE(byFlags == expected) << "the pipe differs from sw-render " << kKnobs;

  const std::string session = scratch.file("session.json");
  writeText(session, nlohmann::json{{"shearwall_session", 1},
                                    {"transfer_function", kEngineTf},
                                    {"render",
                                     {{"classification", "preintegrated"},
                                      {"slice_samples", 3},
                                      {"opacity_correction", "frame"}}}}
                         .dump(2));
  const Image8 bySession =
      readPng8(display(scratch, config, "--session '" + session + "'", "session") + "/" + file);
  EXPECT_TRUE(bySession == expected) << "the session's settings did not reach the compositors";
}

}  // namespace
}  // namespace sw::test::display
