// Kooima's generalized perspective projection of known screens. Oracles: the analytic
// frustum of an axis-aligned screen, l = (x_left - eye_x) n / d and so on (a centred eye
// gives the symmetric +-w/2 n/d, +-h/2 n/d), the same for a CAVE side wall worked out by
// hand, and the defining property that the projection maps the screen's corners to the
// corners of normalised device coordinates. Tolerances: 1e-15 for frusta (a few roundings
// of values near 1), 1e-12 for the clip-space round trip (a 4x4 product and a division).

#include "stereo/off_axis_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace sw::stereo {
namespace {

constexpr double kTol = 1e-15;

TEST(OffAxisProjection, CentredEyeGivesTheSymmetricFrustum) {
  const double w = 0.6, h = 0.34, d = 0.6, n = 0.1;
  const Screen s = screenFromCentre("m", {0.0, 0.0, -d}, w, h, 0, 0, 0);
  const OffAxisProjection p = offAxisProjection(s, glm::dvec3(0.0), n);
  EXPECT_TRUE(p.eyeInFront());
  EXPECT_NEAR(p.eyeDistance, d, kTol);
  EXPECT_NEAR(p.frustum.left, -w / 2 * n / d, kTol);
  EXPECT_NEAR(p.frustum.right, w / 2 * n / d, kTol);
  EXPECT_NEAR(p.frustum.bottom, -h / 2 * n / d, kTol);
  EXPECT_NEAR(p.frustum.top, h / 2 * n / d, kTol);
  EXPECT_EQ(p.frustum.near, n);
}

TEST(OffAxisProjection, OffCentreEyeGivesTheAnalyticAsymmetricFrustum) {
  // Screen x in [-0.3, 0.3], y in [-0.17, 0.17] at z = 0; eye at (ex, ey, ez).
  const Screen s = screenFromCorners("m", {-0.3, -0.17, 0}, {0.3, -0.17, 0}, {-0.3, 0.17, 0});
  const glm::dvec3 eye(0.12, -0.05, 0.8);
  const double n = 1.0;
  const OffAxisProjection p = offAxisProjection(s, eye, n);
  EXPECT_NEAR(p.eyeDistance, 0.8, kTol);
  EXPECT_NEAR(p.frustum.left, (-0.3 - 0.12) * n / 0.8, kTol);
  EXPECT_NEAR(p.frustum.right, (0.3 - 0.12) * n / 0.8, kTol);
  EXPECT_NEAR(p.frustum.bottom, (-0.17 + 0.05) * n / 0.8, kTol);
  EXPECT_NEAR(p.frustum.top, (0.17 + 0.05) * n / 0.8, kTol);
}

TEST(OffAxisProjection, CaveLeftWallFrustum) {
  // The left wall x = -1.5, viewed along -x: right axis -z, up +y. Eye (0.3, 1.7, 0.4) is
  // d = 1.8 from it; LL - eye = (-1.8, -1.7, 1.1), LR - eye = (-1.8, -1.7, -1.9).
  const Screen s = screenFromCorners("left", {-1.5, 0, 1.5}, {-1.5, 0, -1.5}, {-1.5, 3, 1.5});
  const OffAxisProjection p = offAxisProjection(s, {0.3, 1.7, 0.4}, 1.0);
  EXPECT_NEAR(p.eyeDistance, 1.8, kTol);
  EXPECT_NEAR(p.frustum.left, -1.1 / 1.8, kTol);
  EXPECT_NEAR(p.frustum.right, 1.9 / 1.8, kTol);
  EXPECT_NEAR(p.frustum.bottom, -1.7 / 1.8, kTol);
  EXPECT_NEAR(p.frustum.top, 1.3 / 1.8, 2 * kTol);
  const FrustumAnglesDeg a = frustumAnglesDeg(p.frustum);
  EXPECT_NEAR(a.left, std::atan(-1.1 / 1.8) * 180.0 / std::acos(-1.0), 1e-12);
}

TEST(OffAxisProjection, NinetyDegreeScreenHasFortyFiveDegreeHalfAngles) {
  const Screen s = screenFromCentre("m", {0.0, 0.0, -1.0}, 2.0, 2.0, 0, 0, 0);
  const FrustumAnglesDeg a = frustumAnglesDeg(offAxisProjection(s, glm::dvec3(0.0), 0.5).frustum);
  EXPECT_NEAR(a.left, -45.0, 1e-12);
  EXPECT_NEAR(a.right, 45.0, 1e-12);
  EXPECT_NEAR(a.bottom, -45.0, 1e-12);
  EXPECT_NEAR(a.top, 45.0, 1e-12);
}

TEST(OffAxisProjection, ProjectionMapsTheScreenCornersToNdcCorners) {
  // A tilted, turned screen and an off-centre eye.
  const Screen s = screenFromCentre("t", {0.4, 1.2, -1.1}, 1.3, 0.8, 25.0, -10.0, 5.0);
  const glm::dvec3 eye(-0.2, 1.6, 0.3);
  const OffAxisProjection p = offAxisProjection(s, eye, 0.05);
  ASSERT_TRUE(p.eyeInFront());
  const glm::dmat4 clipFromRoom = clipFromView(p, 100.0) * viewFromRoom(p);
  const struct {
    glm::dvec3 corner;
    double x, y;
  } cases[] = {{s.lowerLeftRoom, -1, -1},
               {s.lowerRightRoom, 1, -1},
               {s.upperLeftRoom, -1, 1},
               {s.upperRightRoom(), 1, 1}};
  double depth = 0.0;
  for (const auto& c : cases) {
    const glm::dvec4 clip = clipFromRoom * glm::dvec4(c.corner, 1.0);
    EXPECT_NEAR(clip.x / clip.w, c.x, 1e-12);
    EXPECT_NEAR(clip.y / clip.w, c.y, 1e-12);
    // All four corners lie in one plane parallel to the near plane: one depth.
    if (&c != &cases[0]) {
      EXPECT_NEAR(clip.z / clip.w, depth, 1e-12);
    }
    depth = clip.z / clip.w;
  }
  // The eye is the view frame's origin.
  const glm::dvec4 eyeView = viewFromRoom(p) * glm::dvec4(eye, 1.0);
  EXPECT_NEAR(glm::length(glm::dvec3(eyeView)), 0.0, 1e-15);
}

TEST(OffAxisProjection, EyeBehindTheScreenIsFlagged) {
  const Screen s = screenFromCentre("m", {0.0, 0.0, 0.0}, 1.0, 1.0, 0, 0, 0);
  EXPECT_FALSE(offAxisProjection(s, {0.0, 0.0, -0.5}, 1.0).eyeInFront());
  EXPECT_FALSE(offAxisProjection(s, {0.3, 0.2, 0.0}, 1.0).eyeInFront());
}

}  // namespace
}  // namespace sw::stereo
