// Culling: screenSeesVolume against brute force. The brute-force oracle shoots a 257 x 257
// grid of rays from the eye through the screen rectangle (border included) and intersects
// each with the box (slab test, t >= 0, closed box). It can only miss an intersection
// thinner than the rays' spacing there, so a case is compared only where the answer is
// robust: the same for the box shrunk and grown by kMarginM on every side, with kMarginM
// larger than the largest distance from any point of the pyramid inside the box to the
// nearest grid ray (checked per case). Then a "seen" box contains a kMarginM-cube around a
// point of the pyramid, which some grid ray passes through, and an "unseen" box is missed by
// every ray. The test also checks that such cases are most of them and that both answers
// occur often, so it cannot pass vacuously.

#include "stereo/volume_visibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <iostream>
#include <limits>
#include <random>

#include "stereo/off_axis_camera.h"
#include "stereo/orientation.h"

namespace sw::stereo {
namespace {

constexpr double kMarginM = 0.04;
constexpr int kGrid = 257;

bool rayMeetsBox(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& half) {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (direction[k] == 0.0) {
      if (origin[k] < -half[k] || origin[k] > half[k]) return false;
      continue;
    }
    double a = (-half[k] - origin[k]) / direction[k];
    double b = (half[k] - origin[k]) / direction[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

bool bruteForceSees(const Screen& screen, const glm::dvec3& eyeRoom, const VolumePlacement& v,
                    const glm::dvec3& half) {
  const int n = kGrid;
  if (!(signedDistanceToPlane(screen, eyeRoom) > 0.0)) return false;
  const CameraSpec c = offAxisCamera(screen, eyeRoom, v);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 p = c.screenLL + (i / double(n - 1)) * (c.screenLR - c.screenLL) +
                           (j / double(n - 1)) * (c.screenUL - c.screenLL);
      if (rayMeetsBox(c.eye, p - c.eye, half)) return true;
    }
  }
  return false;
}

// An upper bound on the distance, inside the grown box, from a ray through the screen to
// the nearest grid ray: half a grid cell's diagonal on the screen, times the largest ratio
// of a box point's distance from the eye to the eye's distance from the screen's plane.
double largestRayGap(const Screen& s, const glm::dvec3& eye, const VolumePlacement& v,
                     const glm::dvec3& half) {
  const double cellHalfDiagonal =
      0.5 * std::hypot(s.width() / (kGrid - 1), s.height() / (kGrid - 1));
  double farthest = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    farthest = std::max(farthest, glm::length(roomFromWorld(v, sign * half) - eye));
  }
  return cellHalfDiagonal * farthest / signedDistanceToPlane(s, eye);
}

TEST(VolumeVisibility, AgreesWithBruteForceOnRandomViews) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, seen = 0, notSeen = 0;
  const int trials = 600;
  for (int trial = 0; trial < trials; ++trial) {
    // A screen about 1 m across, 0.5 to 1.5 m in front of the eye, turned at random; the
    // volume up to 2 m away from the eye, 0.3 to 1 m big, turned at random, with a random
    // (non-cubic) bounding box. Both the volume in front of and behind the screen occur.
    const Screen s = screenFromCentre("s", {0.5 * u(rng), 0.5 * u(rng), -1.0 + 0.5 * u(rng)},
                                      0.6 + 0.4 * std::abs(u(rng)), 0.4 + 0.4 * std::abs(u(rng)),
                                      30.0 * u(rng), 30.0 * u(rng), 30.0 * u(rng));
    const glm::dvec3 eye(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    VolumePlacement v;
    v.centreRoom = {1.2 * u(rng), 1.2 * u(rng), -0.8 + 1.0 * u(rng)};
    v.size = 0.3 + 0.7 * std::abs(u(rng));
    v.roomFromWorldRotation =
        glm::mat3_cast(glm::normalize(glm::dquat(u(rng), u(rng), u(rng), u(rng))));
    // Every half-extent is at least 45 mm, more than the margin.
    const glm::dvec3 half(0.5, 0.2 + 0.3 * std::abs(u(rng)), 0.15 + 0.35 * std::abs(u(rng)));
    const glm::dvec3 margin(kMarginM / v.size);
    const bool shrunk = screenSeesVolume(s, eye, v, half - margin);
    const bool grown = screenSeesVolume(s, eye, v, half + margin);
    const bool exact = screenSeesVolume(s, eye, v, half);
    // Monotone in the box: a box inside another is seen only if the bigger one is.
    EXPECT_TRUE(!shrunk || exact);
    EXPECT_TRUE(!exact || grown);
    if (shrunk != grown) continue;
    if (!(largestRayGap(s, eye, v, half + margin) < kMarginM)) continue;
    ++compared;
    (exact ? seen : notSeen)++;
    EXPECT_EQ(exact, bruteForceSees(s, eye, v, half)) << "trial " << trial;
  }
  std::cout << compared << " of " << trials << " compared, " << seen << " seen\n";
  EXPECT_GT(compared, trials * 6 / 10);
  EXPECT_GT(seen, trials / 5);
  EXPECT_GT(notSeen, trials / 5);
}

TEST(VolumeVisibility, KnownCases) {
  // Desktop: a monitor at z = 0, eye at z = 0.6, the unit box scaled to 0.25 m just behind.
  const Screen monitor = screenFromCentre("m", {0.0, 0.0, 0.0}, 0.6, 0.34, 0, 0, 0);
  VolumePlacement v;
  v.centreRoom = {0.0, 0.0, -0.15};
  v.size = 0.25;
  EXPECT_TRUE(screenSeesVolume(monitor, {0.0, 0.0, 0.6}, v));
  // The eye behind the monitor sees nothing, even with the volume "in view".
  EXPECT_FALSE(screenSeesVolume(monitor, {0.0, 0.0, -1.0}, v));
  // A volume off to the side, outside the frustum, but whose bounding sphere would reach it.
  v.centreRoom = {0.9, 0.0, -0.15};
  EXPECT_FALSE(screenSeesVolume(monitor, {0.0, 0.0, 0.6}, v));
  // A volume between the eye and the screen is still seen (clipping is at the eye).
  v.centreRoom = {0.0, 0.0, 0.3};
  v.size = 0.05;
  EXPECT_TRUE(screenSeesVolume(monitor, {0.0, 0.0, 0.6}, v));
  // A volume behind the eye is not.
  v.centreRoom = {0.0, 0.0, 0.9};
  EXPECT_FALSE(screenSeesVolume(monitor, {0.0, 0.0, 0.6}, v));
  // The eye inside the volume sees it.
  v.centreRoom = {0.0, 0.0, 0.6};
  EXPECT_TRUE(screenSeesVolume(monitor, {0.0, 0.0, 0.6}, v));
}

// Only the 7 face axes (box faces, pyramid sides), as a test without the edge-edge axes.
bool faceAxesSeparate(const glm::dvec3& apex, const glm::dvec3 (&edges)[4],
                      const glm::dvec3& half) {
  auto separates = [&](const glm::dvec3& axis) {
    const double r =
        half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
    bool up = false, down = false;
    for (const glm::dvec3& e : edges) {
      up = up || glm::dot(e, axis) > 0.0;
      down = down || glm::dot(e, axis) < 0.0;
    }
    const double a = glm::dot(apex, axis);
    return (!down && a > r) || (!up && a < -r);
  };
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 axis(0.0);
    axis[k] = 1.0;
    if (separates(axis)) return true;
  }
  for (int i = 0; i < 4; ++i)
    if (separates(glm::cross(edges[i], edges[(i + 1) % 4]))) return true;
  return false;
}

bool bruteForcePyramid(const glm::dvec3& apex, const glm::dvec3 (&edges)[4],
                       const glm::dvec3& half) {
  const int n = kGrid;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double fx = i / double(n - 1), fy = j / double(n - 1);
      const glm::dvec3 direction = (1 - fy) * ((1 - fx) * edges[0] + fx * edges[1]) +
                                   fy * ((1 - fx) * edges[3] + fx * edges[2]);
      if (rayMeetsBox(apex, direction, half)) return true;
    }
  }
  return false;
}

TEST(VolumeVisibility, EdgeAxesMatterWhereFaceAxesDoNotSeparate) {
  // A diamond pyramid along -z and a box beside one of its slanted edges, found by search:
  // no face axis separates them, yet they are apart (even with the box 10% bigger, by brute
  // force), so only an edge-edge cross product can tell.
  const glm::dvec3 edges[4] = {{0, -1, -1}, {1, 0, -1}, {0, 1, -1}, {-1, 0, -1}};
  const glm::dvec3 apex(0.15, -1.1, -0.25);
  const glm::dvec3 half(0.5);
  ASSERT_FALSE(faceAxesSeparate(apex, edges, half));
  EXPECT_FALSE(bruteForcePyramid(apex, edges, 1.1 * half));
  EXPECT_FALSE(pyramidMeetsBox(apex, edges, half));
  // Moved towards the pyramid's axis it meets it.
  EXPECT_TRUE(pyramidMeetsBox(apex + glm::dvec3(0.0, 0.5, 0.0), edges, half));
  EXPECT_TRUE(bruteForcePyramid(apex + glm::dvec3(0.0, 0.5, 0.0), edges, half));
}

}  // namespace
}  // namespace sw::stereo
