// A dolly zoom to infinity (docs/shear-warp.md, "The extremes"): the eye recedes along one
// direction while the field of view narrows so that the volume keeps its size on the screen,
// tan(fovy / 2) = (H / 2) / D for a parallel view of height H. Perspective then converges to
// parallel projection: the rays' spread over the volume falls as L / D (L the volume's size),
// so each renderer's image approaches its own parallel image. The oracle is that parallel
// image, rendered by the same renderer (so only the projection differs), and the reference's
// own convergence beside shear-warp's.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "extremes_support.h"

namespace sw {
namespace {

constexpr int kSize = 64;
constexpr double kViewHeight = 1.5;  // world units, what fovy 30 spans at 2.8

CameraSpec dolly(const glm::dvec3& direction, double distance) {
  CameraSpec c;
  c.eye = distance * direction;
  c.fovyDeg = glm::degrees(2.0 * std::atan(0.5 * kViewHeight / distance));
  return c;
}

Image renderBoth(bool reference, const volume::Volume& v, const volume::TransferFunction& tf,
                 const CameraSpec& camera) {
  return reference ? test::renderReference(v, tf, camera, kSize, kSize)
                   : test::renderShearWarp(v, tf, camera, kSize, kSize).image;
}

// Measured RMSE against the parallel image at D = 3, 30, 300, 3e3, 3e4, 3e5, 3e6, 3e9:
//   shear-warp 0.142 0.0252 0.0101 5.8e-4 5.8e-5 5.9e-6 8.2e-7 1.6e-7
//   reference  0.160 0.0252 0.0024 2.5e-4 2.5e-5 2.7e-6 9.4e-7 9.3e-7
// so about 1.7 / D (at most 2.4 / D) down to a floor near 1e-6 (float pixels, and the
// reference's step choice); the bounds are 4 / D, monotone until 2e-6, and 2e-6 at the end.
// The direction is deliberately generic: along (0.35, 0.25, 1) the parallel rays leave
// through the side faces exactly at slices (sJ = 1/4 on a whole-pixel grid), where a sample
// on the domain's boundary is in or out by rounding, and shear-warp then plateaus at RMSE
// 0.023 against its parallel image (measured), the one-slice band of the side faces.
// Past 1e12 voxels the factorization counts the eye as at infinity (parallel); at 3e13 world
// units the camera matrix itself has no digits left (tan(fovy / 2) = 2.5e-14) and both
// renderers drift: RMSE 0.0029 (shear-warp) and 0.0044 (reference), bounded by 0.01 there.
TEST(DollyZoom, PerspectiveConvergesToParallelAsTheEyeRecedes) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const glm::dvec3 direction = glm::normalize(glm::dvec3(0.3141, 0.2718, 1.0));
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = 3.0 * direction;
  parallel.orthoHeight = kViewHeight;
  constexpr double kFloor = 2e-6;
  for (bool reference : {false, true}) {
    const char* name = reference ? "reference" : "shear-warp";
    const Image limit = renderBoth(reference, volume, tf, parallel);
    double previous = INFINITY;
    for (double distance : {3.0, 30.0, 300.0, 3e3, 3e4, 3e5, 3e6, 3e9}) {
      const Image image = renderBoth(reference, volume, tf, dolly(direction, distance));
      const double error = test::rmseRgb(image, limit);
      std::printf("%s at %g: RMSE against parallel %.3g\n", name, distance, error);
      EXPECT_EQ(test::nonFinitePixels(image), 0) << name << " " << distance;
      if (distance >= 30.0) {
        EXPECT_LT(error, std::max(4.0 / distance, kFloor)) << name << " " << distance;
      }
      EXPECT_TRUE(error < previous || error < kFloor) << name << " " << distance;
      previous = error;
    }
    EXPECT_LT(previous, kFloor) << name;
    const Image atInfinity = renderBoth(reference, volume, tf, dolly(direction, 3e13));
    EXPECT_EQ(test::nonFinitePixels(atInfinity), 0) << name;
    EXPECT_LT(test::rmseRgb(atInfinity, limit), 0.01) << name;
  }
}

}  // namespace
}  // namespace sw
