// The CameraSpec of a pipe in docs/rendering-contract.md's world frame. Oracles: (1) a placement
// worked out by hand (exact: quarter-turn rotation, power-of-two size); (2) round trips of the
// world-frame eye and corners back to the room under random rotated, scaled, offset
// placements; (3) stereo disparity: a point at distance D seen on a screen at distance d by
// eyes IOD apart appears IOD (D - d) / D apart on the screen (similar triangles), measured
// here through docs/rendering-contract.md's pixel formula on the world-frame cameras. Tolerances:
// 1e-12 m for round trips and disparities (a few roundings of metre-sized values through two
// similarity maps and a ray-plane intersection).

#include "stereo/off_axis_camera.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <random>

#include "core/camera_spec.h"
#include "stereo/observer.h"
#include "stereo/orientation.h"

namespace sw::stereo {
namespace {

TEST(OffAxisCamera, HandWorkedPlacement) {
  VolumePlacement v;
  v.centreRoom = {0.0, 1.2, 0.0};
  v.size = 0.5;
  v.roomFromWorldRotation = rotationFromHeadingPitchRoll(90.0, 0.0, 0.0);
  const Screen front = screenFromCorners("front", {-1.5, 0, -1.5}, {1.5, 0, -1.5}, {-1.5, 3, -1.5});
  const CameraSpec c = offAxisCamera(front, {0.0, 1.7, 1.2}, v);
  EXPECT_EQ(c.projection, Projection::kOffAxis);
  EXPECT_FALSE(c.near.has_value());
  // world = Ry(90)^T (room - centre) / 0.5, and Ry(90)^T (x, y, z) = (-z, y, x).
  EXPECT_EQ(c.screenLL, glm::dvec3(3.0, -2.4, -3.0));
  EXPECT_EQ(c.screenLR, glm::dvec3(3.0, -2.4, 3.0));
  EXPECT_EQ(c.screenUL, glm::dvec3(3.0, 3.6, -3.0));
  EXPECT_EQ(c.eye, glm::dvec3(-2.4, 1.0, 0.0));
  EXPECT_NO_THROW(validateCamera(c));
}

TEST(OffAxisCamera, CornersAndEyeMapBackToTheRoom) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Screen s = screenFromCentre("s", {0.2, 1.4, -1.0}, 1.6, 0.9, 15.0, 5.0, 0.0);
  const glm::dvec3 eye(0.1, 1.6, 0.8);
  for (int trial = 0; trial < 50; ++trial) {
    VolumePlacement v;
    v.centreRoom = {u(rng), 1.0 + u(rng), u(rng)};
    v.size = 0.2 + std::abs(u(rng));
    v.roomFromWorldRotation =
        glm::mat3_cast(glm::normalize(glm::dquat(u(rng), u(rng), u(rng), u(rng))));
    const CameraSpec c = offAxisCamera(s, eye, v);
    EXPECT_NO_THROW(validateCamera(c));  // still a rectangle with the eye in front
    const glm::dvec3 pairs[4][2] = {{c.eye, eye},
                                    {c.screenLL, s.lowerLeftRoom},
                                    {c.screenLR, s.lowerRightRoom},
                                    {c.screenUL, s.upperLeftRoom}};
    for (const auto& pair : pairs) {
      const glm::dvec3 room = roomFromWorld(v, pair[0]);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(room[k], pair[1][k], 1e-12);
    }
    // Edge lengths scale by 1 / size.
    EXPECT_NEAR(glm::length(c.screenLR - c.screenLL), s.width() / v.size, 1e-12 / v.size);
  }
}

// Where the ray from the camera's eye through `pointWorld` crosses the screen, as the
// continuous pixel coordinates (px, py) of docs/rendering-contract.md's formula
// LL + (px + 0.5)/W (LR - LL) + (1 - (py + 0.5)/H) (UL - LL), solved for px and py.
glm::dvec2 pixelOf(const CameraSpec& c, const glm::dvec3& pointWorld, int w, int h) {
  const glm::dvec3 across = c.screenLR - c.screenLL;
  const glm::dvec3 up = c.screenUL - c.screenLL;
  const glm::dvec3 normal = glm::cross(across, up);
  const glm::dvec3 direction = pointWorld - c.eye;
  const double t = glm::dot(c.screenLL - c.eye, normal) / glm::dot(direction, normal);
  const glm::dvec3 hit = c.eye + t * direction - c.screenLL;
  const double fx = glm::dot(hit, across) / glm::dot(across, across);
  const double fy = glm::dot(hit, up) / glm::dot(up, up);
  return {fx * w - 0.5, (1.0 - fy) * h - 0.5};
}

TEST(OffAxisCamera, StereoDisparityIsIodTimesDMinusSmallDOverD) {
  const double d = 0.6;  // screen distance, metres
  const double screenWidth = 0.6;
  const int w = 1200, h = 680;
  Observer o;
  o.head.positionRoom = {0.0, 1.2, 0.6};
  const Screen s = screenFromCentre("m", {0.0, 1.2, 0.6 - d}, screenWidth, 0.34, 0, 0, 0);
  VolumePlacement v;  // rotated, scaled and offset, so the world frame is not the room's
  v.centreRoom = {0.05, 1.1, -0.2};
  v.size = 0.3;
  v.roomFromWorldRotation = rotationFromHeadingPitchRoll(30.0, 20.0, -10.0);
  const CameraSpec left = offAxisCamera(s, eyeRoom(o, Eye::kLeft), v);
  const CameraSpec right = offAxisCamera(s, eyeRoom(o, Eye::kRight), v);
  for (double D : {0.3, 0.6, 0.9, 1.5, 4.0}) {
    SCOPED_TRACE(D);
    // A point at depth D in front of the head (its eyes look along -z), a little off axis.
    const glm::dvec3 pointWorld = worldFromRoom(v, {0.04, 1.23, 0.6 - D});
    const glm::dvec2 pl = pixelOf(left, pointWorld, w, h);
    const glm::dvec2 pr = pixelOf(right, pointWorld, w, h);
    const double disparityM = (pr.x - pl.x) / w * screenWidth;
    EXPECT_NEAR(disparityM, o.iod * (D - d) / D, 1e-12);
    EXPECT_NEAR(pr.y, pl.y, 1e-9);  // eyes on a horizontal line: no vertical disparity
  }
}

}  // namespace
}  // namespace sw::stereo
