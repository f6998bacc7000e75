// Mouse navigation and stereo eyes (tools/common/orbit_camera.h, stereo_cameras.h) against
// geometry worked out by hand: an orbit keeps the distance and a full turn returns the
// camera, a quarter yaw from +z looking at the origin lands on +x, a pan moves eye and center
// by the view height times the fraction, and the two stereo eyes share the mono view's screen
// rectangle at the center, their eyes sep apart. Tolerances are double rounding of a few
// rotations.

#include "common/orbit_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "common/stereo_cameras.h"

namespace sw::tools {
namespace {

constexpr double kTolerance = 1e-12;

void expectNear(const glm::dvec3& a, const glm::dvec3& b) {
  EXPECT_LT(glm::length(a - b), kTolerance)
      << a.x << "," << a.y << "," << a.z << " vs " << b.x << "," << b.y << "," << b.z;
}

CameraSpec frontCamera() {
  CameraSpec c;
  c.eye = {0.0, 0.0, 2.0};
  return c;
}

TEST(OrbitCamera, AQuarterYawMovesTheEyeToTheRightAndKeepsItsDistance) {
  CameraSpec c = frontCamera();
  orbit(c, std::numbers::pi / 2.0, 0.0);
  expectNear(c.eye, {2.0, 0.0, 0.0});
  expectNear(c.up, {0.0, 1.0, 0.0});
  orbit(c, 0.0, std::numbers::pi / 2.0);  // then up over the top
  expectNear(c.eye, {0.0, 2.0, 0.0});
  expectNear(c.up, {-1.0, 0.0, 0.0});
}

TEST(OrbitCamera, AFullTurnReturnsTheCameraAndEveryStepKeepsTheDistance) {
  CameraSpec c = frontCamera();
  c.center = {0.1, -0.2, 0.3};
  c.up = {0.0, 1.0, 0.2};
  const CameraSpec start = c;
  const double distance = glm::length(c.eye - c.center);
  for (int i = 0; i < 8; ++i) {
    orbit(c, std::numbers::pi / 4.0, 0.0);
    EXPECT_NEAR(glm::length(c.eye - c.center), distance, kTolerance);
  }
  expectNear(c.eye, start.eye);
  for (int i = 0; i < 8; ++i) orbit(c, 0.0, std::numbers::pi / 4.0);
  expectNear(c.eye, start.eye);
  expectNear(c.center, start.center);
}

TEST(OrbitCamera, PanMovesEyeAndCenterByTheViewHeight) {
  CameraSpec c = frontCamera();
  c.fovyDeg = 90.0;  // view height at distance 2: 2 * 2 * tan(45) = 4
  EXPECT_NEAR(viewHeightAtCenter(c), 4.0, kTolerance);
  pan(c, 0.25, -0.5);
  expectNear(c.center, {1.0, -2.0, 0.0});
  expectNear(c.eye, {1.0, -2.0, 2.0});
}

TEST(OrbitCamera, ZoomScalesTheDistanceOrTheParallelHeight) {
  CameraSpec c = frontCamera();
  zoom(c, 0.5);
  expectNear(c.eye, {0.0, 0.0, 1.0});
  zoom(c, 1e-9);
  EXPECT_NEAR(glm::length(c.eye), 1e-3, kTolerance);
  c.projection = Projection::kParallel;
  zoom(c, 2.0);
  EXPECT_EQ(c.orthoHeight, 2.0);
}

TEST(StereoCameras, PerspectiveEyesShareTheMonoScreenAtTheCenter) {
  CameraSpec mono = frontCamera();
  mono.fovyDeg = 90.0;  // screen at z = 0: 4 high, aspect 1.5: 6 wide
  const auto eyes = stereoCameras(mono, 1.5, 0.1);
  for (const CameraSpec& e : eyes) {
    EXPECT_EQ(e.projection, Projection::kOffAxis);
    expectNear(e.screenLL, {-3.0, -2.0, 0.0});
    expectNear(e.screenLR, {3.0, -2.0, 0.0});
    expectNear(e.screenUL, {-3.0, 2.0, 0.0});
  }
  expectNear(eyes[0].eye, {-0.05, 0.0, 2.0});
  expectNear(eyes[1].eye, {0.05, 0.0, 2.0});
}

TEST(StereoCameras, ParallelEyesTurnAboutTheCenter) {
  CameraSpec mono = frontCamera();
  mono.projection = Projection::kParallel;
  const auto eyes = stereoCameras(mono, 1.0, 0.2);
  EXPECT_EQ(eyes[0].projection, Projection::kParallel);
  EXPECT_LT(eyes[0].eye.x, 0.0);
  EXPECT_GT(eyes[1].eye.x, 0.0);
  EXPECT_NEAR(eyes[1].eye.x - eyes[0].eye.x, 2.0 * 2.0 * std::sin(std::atan2(0.1, 2.0)),
              kTolerance);
}

}  // namespace
}  // namespace sw::tools
