// sw-render --session (docs/sessions.md): the oracle is sw-render given the same view, size,
// TF and settings as flags; the two PNGs must be byte for byte the same, since both runs reach
// the same renderer with the same numbers (a session's numbers round-trip exactly). And the
// errors: a flag the session fixes, and a session with no volume when --volume is absent.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kRender = std::string(SW_TOOLS_DIR) + "/sw-render/sw-render";

constexpr const char* kSession = R"({
  "shearwall_session": 1,
  "volume": "synthetic:engine:32x32x14",
  "image": {"width": 48, "height": 36},
  "camera": {"projection": "perspective", "eye": [1.1, 0.7, 1.9], "center": [0.02, -0.03, 0],
             "up": [0, 1, 0.1], "fovy_deg": 33},
  "transfer_function": "0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9",
  "render": {"quality": 1.5, "interpolation": "nearest", "early_termination": 0.97,
             "opacity_correction": "frame", "classification": "preintegrated",
             "slice_samples": 3, "background": [0.1, 0.2, 0.3]}
})";

TEST(SwRenderSession, RendersTheSameImageAsTheSameFlags) {
  test::ScratchDir dir;
  test::writeText(dir.file("s.json"), kSession);
  const auto a = test::runCommand(kRender + " --session " + dir.file("s.json") + " --out " +
                                  dir.file("session.png"));
  ASSERT_EQ(a.status, 0) << a.output;
  const auto b = test::runCommand(
      kRender +
      " --volume synthetic:engine:32x32x14 --size 48x36 --eye 1.1,0.7,1.9 --center 0.02,-0.03,0"
      " --up 0,1,0.1 --fovy 33 --tf 0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9"
      " --quality 1.5 --interp nearest --early-termination 0.97 --opacity-correction frame"
      " --classification preintegrated --slice-samples 3"
      " --background 0.1,0.2,0.3 --out " +
      dir.file("flags.png"));
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_EQ(test::readBytes(dir.file("session.png")), test::readBytes(dir.file("flags.png")));
}

TEST(SwRenderSession, RefusesFlagsTheSessionFixesAndNeedsAVolume) {
  test::ScratchDir dir;
  test::writeText(dir.file("s.json"), kSession);
  const auto a = test::runCommand(kRender + " --session " + dir.file("s.json") +
                                  " --quality 2 --out " + dir.file("a.png"));
  EXPECT_EQ(a.status, 1);
  EXPECT_THAT(a.output, HasSubstr("--session: a session fixes the view, size, TF and settings: "
                                  "drop --quality"));
  test::writeText(dir.file("none.json"), R"({"shearwall_session": 1})");
  const auto b = test::runCommand(kRender + " --session " + dir.file("none.json") + " --out " +
                                  dir.file("b.png"));
  EXPECT_EQ(b.status, 1);
  EXPECT_THAT(b.output, HasSubstr("--volume: required"));
}

}  // namespace
}  // namespace sw
