// The check report of desktop-stereo.toml, worked out by hand: the monitor x in [-0.3, 0.3],
// y in [-0.17, 0.17] at z = 0, eyes at (-+0.032, 0, 0.6), the volume centred at
// (0, 0, -0.15) with size 0.25, so world = (room - centre) / 0.25 and the frustum at 1 m is
// (x_edge - eye_x) / 0.6. Tolerance 1e-15 (a few roundings of values below 4).

#include "stereo/check_report.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/parse.h"
#include "stereo/off_axis_camera.h"

namespace sw::stereo {
namespace {

constexpr double kTol = 1e-15;

void expectVec(const glm::dvec3& actual, const glm::dvec3& expected) {
  EXPECT_NEAR(actual.x, expected.x, kTol);
  EXPECT_NEAR(actual.y, expected.y, kTol);
  EXPECT_NEAR(actual.z, expected.z, kTol);
}

DisplayConfig desktopStereo() {
  return loadDisplayConfig(std::string(SW_SOURCE_DIR) + "/config/desktop-stereo.toml");
}

TEST(CheckReport, DesktopStereoByHand) {
  const auto report = checkReport(desktopStereo(), 0);
  ASSERT_EQ(report.size(), 2u);
  const PipeCheck& left = report[0];
  const PipeCheck& right = report[1];
  EXPECT_EQ(left.pipe, "monitor-left");
  EXPECT_EQ(left.screen, "monitor");
  EXPECT_EQ(left.eye, Eye::kLeft);
  EXPECT_EQ(right.eye, Eye::kRight);
  EXPECT_EQ(left.width, 1200);
  EXPECT_EQ(left.height, 680);
  EXPECT_EQ(left.group, 0);
  EXPECT_EQ(right.group, 1);
  EXPECT_EQ(left.outputFile, "monitor-left.png");
  EXPECT_EQ(left.camera.projection, Projection::kOffAxis);

  expectVec(left.eyeRoom, {-0.032, 0.0, 0.6});
  expectVec(left.camera.eye, {-0.128, 0.0, 3.0});
  expectVec(right.camera.eye, {0.128, 0.0, 3.0});
  expectVec(left.camera.screenLL, {-1.2, -0.68, 0.6});
  expectVec(left.camera.screenLR, {1.2, -0.68, 0.6});
  expectVec(left.camera.screenUL, {-1.2, 0.68, 0.6});

  EXPECT_NEAR(left.eyeDistance, 0.6, kTol);
  EXPECT_NEAR(left.frustum.near, 1.0, 0.0);
  EXPECT_NEAR(left.frustum.left, (-0.3 + 0.032) / 0.6, kTol);
  EXPECT_NEAR(left.frustum.right, (0.3 + 0.032) / 0.6, kTol);
  EXPECT_NEAR(left.frustum.bottom, -0.17 / 0.6, kTol);
  EXPECT_NEAR(left.frustum.top, 0.17 / 0.6, kTol);
  EXPECT_NEAR(right.frustum.left, -(0.3 + 0.032) / 0.6, kTol);
  EXPECT_NEAR(left.anglesDeg.top, std::atan(0.17 / 0.6) * 180.0 / std::acos(-1.0), 1e-12);
  EXPECT_TRUE(left.seesVolume);
}

TEST(CheckReport, SwRenderArgumentsRoundTrip) {
  // The text parses back (as sw-render parses it) to the same camera, bit for bit.
  for (const PipeCheck& check : checkReport(desktopStereo(), 0)) {
    std::istringstream words(swRenderViewArguments(check));
    std::string eyeFlag, eye, screenFlag, screen, sizeFlag, size;
    words >> eyeFlag >> eye >> screenFlag >> screen >> sizeFlag >> size;
    EXPECT_EQ(eyeFlag, "--eye");
    EXPECT_EQ(screenFlag, "--screen");
    EXPECT_EQ(sizeFlag, "--size");
    EXPECT_EQ(size, "1200x680");
    EXPECT_EQ(parseVec3(eye, "--eye"), check.camera.eye);
    const auto corners = split(screen, ':');
    ASSERT_EQ(corners.size(), 3u);
    EXPECT_EQ(parseVec3(corners[0], "LL"), check.camera.screenLL);
    EXPECT_EQ(parseVec3(corners[1], "LR"), check.camera.screenLR);
    EXPECT_EQ(parseVec3(corners[2], "UL"), check.camera.screenUL);
  }
}

TEST(CheckReport, LaterFramesFollowThePath) {
  // desktop-stereo.toml turns the volume 2 degrees per frame, so at frame 45 by 90 degrees
  // about +y: world = Ry(90)^T (room - centre) / size, and Ry(90)^T (x, y, z) = (-z, y, x).
  const DisplayConfig config = desktopStereo();
  const auto report = checkReport(config, 45);
  const PipeCheck& left = report[0];
  // Room LL (-0.3, -0.17, 0) - centre = (-0.3, -0.17, 0.15) -> world (-0.6, -0.68, -1.2).
  EXPECT_NEAR(left.camera.screenLL.x, -0.6, 1e-12);
  EXPECT_NEAR(left.camera.screenLL.y, -0.68, 1e-12);
  EXPECT_NEAR(left.camera.screenLL.z, -1.2, 1e-12);
  const FrameState state = config.path.frame(45);
  const CameraSpec direct = offAxisCamera(config.screens[0], left.eyeRoom, state.volume);
  EXPECT_EQ(direct.screenUL, left.camera.screenUL);
  EXPECT_EQ(direct.eye, left.camera.eye);
  // The head does not move on a rotation path: the room-frame frustum is frame 0's.
  EXPECT_EQ(left.frustum.left, checkReport(config, 0)[0].frustum.left);
}

}  // namespace
}  // namespace sw::stereo
