// sw-display --session S (docs/sessions.md, "Sessions in an installation"): the session's
// volume, TF and settings on every pipe, its view's orientation as the volume's in the room.
//
// Oracle: the flag-driven run of the same installation. A session whose TF, quality and
// background differ from the defaults, with the default camera (whose view turns nothing),
// must give the very pipe image that --volume --tf --quality --background give: both runs
// take one path from the parsed settings on, so any difference (a setting not applied, or
// applied to one pipe only) is a bug; tolerance none. A session whose camera looks from +x
// must give the image of the flag run whose configuration turns the volume by heading = -90
// (that camera's view rotation, worked out by hand: world +x comes towards the observer),
// again exactly: both rotations are exact (glm::lookAt of axis-aligned vectors,
// rotationAboutUp at multiples of 90). A bad session file is one clear line, exit status 1.
// The pipe warps on the CPU, so no EGL is needed; no window opens.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "display_test_support.h"

namespace sw::test::display {
namespace {

constexpr const char* kPipeFile = "f0000/monitor-mono.png";

nlohmann::json tfSession(const nlohmann::json& eye) {
  return {{"shearwall_session", 1},
          {"volume", kEngineVolume},
          {"camera", {{"eye", eye}, {"center", {0.0, 0.0, 0.0}}, {"up", {0.0, 1.0, 0.0}}}},
          {"transfer_function", kEngineTf},
          {"render", {{"quality", 1.5}, {"background", {0.1, 0.15, 0.2}}}}};
}

// sw-display's one pipe image of `config` with `args`, launched here, warped on the CPU.
Image8 pipeImage(const ScratchDir& scratch, const std::string& tag, const std::string& config,
                 const std::string& args) {
  const std::string out = scratch.file(tag);
  const ToolRun run = runTool(scratch, tag, tool("sw-display"),
                              "--config '" + config + "' " + args +
                                  " --launch local --frames 1 --path fixed --pipe-size 96x72"
                                  " --warp cpu --png-alpha --out '" +
                                  out + "'",
                              90);
  EXPECT_EQ(run.status, 0) << describe(run);
  return readPng8(out + "/" + kPipeFile);
}

const std::string kFlags = std::string("--volume ") + kEngineVolume + " --tf '" + kEngineTf +
                           "' --quality 1.5 --background 0.1,0.15,0.2";

TEST(DisplaySession, TheSessionsSettingsGiveTheFlagDrivenPipeImage) {
  ScratchDir scratch;
  const std::string session = scratch.file("session.json");
  writeText(session, tfSession({0.0, 0.0, 2.8}).dump(2));
  const std::string config = shippedConfig("desktop-mono.toml");
  const Image8 fromSession = pipeImage(scratch, "session", config, "--session '" + session + "'");
  const Image8 fromFlags = pipeImage(scratch, "flags", config, kFlags);
  const Image8 defaults =
      pipeImage(scratch, "defaults", config, std::string("--volume ") + kEngineVolume);
  ASSERT_GT(coveredPixels(fromFlags), 500) << "the pipe must show the volume";
  ASSERT_FALSE(fromFlags == defaults) << "the session's TF must differ from the default's";
  EXPECT_TRUE(fromSession == fromFlags);
}

TEST(DisplaySession, TheSessionsViewTurnsTheVolumeInTheRoom) {
  ScratchDir scratch;
  const std::string session = scratch.file("side.json");
  writeText(session, tfSession({2.8, 0.0, 0.0}).dump(2));
  std::ifstream in(shippedConfig("desktop-mono.toml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string turned = text.str();
  const std::string size = "size = 0.25";
  ASSERT_NE(turned.find(size), std::string::npos);
  turned.insert(turned.find(size) + size.size(), "\nheading = -90.0");
  const std::string turnedConfig = scratch.file("turned.toml");
  writeText(turnedConfig, turned);
  const std::string config = shippedConfig("desktop-mono.toml");
  const Image8 fromSession = pipeImage(scratch, "session", config, "--session '" + session + "'");
  const Image8 fromTurn = pipeImage(scratch, "turned", turnedConfig, kFlags);
  const Image8 unturned = pipeImage(scratch, "unturned", config, kFlags);
  ASSERT_FALSE(fromTurn == unturned) << "the engine must look different from the side";
  EXPECT_TRUE(fromSession == fromTurn);
}

TEST(DisplaySession, ABadSessionFileIsOneClearError) {
  ScratchDir scratch;
  const std::string config = shippedConfig("desktop-mono.toml");
  const std::string typo = scratch.file("typo.json");
  writeText(typo, R"({"shearwall_session": 1, "render": {"qualty": 2}})");
  // Pre-integration travels to the compositors (protocol 4): only an unknown word is wrong.
  const std::string unknown = scratch.file("pre.json");
  writeText(unknown, R"({"shearwall_session": 1, "render": {"classification": "pre"}})");
  const std::string missing = scratch.file("missing.json");
  for (const auto& [path, expected] :
       {std::pair{typo, typo + ": render"},
        std::pair{unknown, unknown + ": render.classification: "}, std::pair{missing, missing}}) {
    SCOPED_TRACE(path);
    const ToolRun run = runTool(
        scratch, "bad", tool("sw-display"),
        "--config '" + config + "' --session '" + path + "' --launch local --frames 1 --warp cpu",
        60);
    EXPECT_EQ(run.status, 1) << describe(run);
    EXPECT_EQ(run.err.rfind("sw-display: " + expected, 0), 0u) << describe(run);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << describe(run);
  }
  // Beside a session, a flag it fixes is refused rather than silently chosen.
  const ToolRun both = runTool(
      scratch, "both", tool("sw-display"),
      "--config '" + config + "' --session '" + typo + "' --quality 2 --launch local --frames 1",
      60);
  EXPECT_EQ(both.status, 1) << describe(both);
  EXPECT_NE(both.err.find("drop --quality"), std::string::npos) << describe(both);
}

}  // namespace
}  // namespace sw::test::display
