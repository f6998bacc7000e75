// Convergence of the reference in its step size. Oracle: the same ray caster at a step 16x
// finer than the finest step under test. Midpoint integration of a piecewise-smooth
// integrand (trilinear scalar, piecewise-linear TF) converges as O(h^2), so each halving
// must shrink the error clearly; we require a factor of 2.5 (4 in theory, less where
// kinks of the TF and of trilinear interpolation fall inside a segment).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/image.h"
#include "reference/ray_caster.h"
#include "test_support.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::reference {
namespace {

struct Scene {
  volume::Volume volume = volume::makeSynthetic("marschner-lobb", volume::LoadOptions{});
  volume::TransferFunction tf =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:0.2:0.3:1:0.02,0.6:1:0.8:0.3:0.3,1:1:1:1:0.6");
  CameraSpec camera;
  Scene() {
    camera.eye = {1.2, 0.9, 2.2};
    camera.fovyDeg = 28.0;
  }
  Image render(double step) const {
    RayCastOptions options;
    options.step = step;
    return rayCast(volume, tf, camera, 48, 48, options);
  }
};

TEST(StepConvergence, FixedStepErrorFallsQuadratically) {
  const Scene scene;
  const Image truth = scene.render(1.0 / 128.0);
  double previous = 0.0;
  for (double step : {0.5, 0.25, 0.125}) {
    const double error = test::maxChannelDifference(scene.render(step), truth);
    std::printf("step %.4f voxels: max error %.3g\n", step, error);
    if (previous > 0.0) {
      EXPECT_GT(previous / error, 2.5) << "halving the step to " << step << " voxels";
    }
    previous = error;
  }
  EXPECT_GT(previous, 0.0) << "a step of 1/8 must differ from 1/128 somewhere";
}

TEST(StepConvergence, AutomaticStepMatchesAFineFixedStepIn8Bit) {
  // The automatic step stops where halving no longer changes a ray's 8-bit pixel. It can
  // still sit one level from a much finer result where the value lies near a rounding
  // boundary, so we allow a difference of 1 in at most 1% of pixels and none larger.
  const Scene scene;
  RayCastOptions automatic;
  RayCastStats stats;
  const Image image = rayCast(scene.volume, scene.tf, scene.camera, 48, 48, automatic, &stats);
  const Image fine = scene.render(1.0 / 256.0);
  int differing = 0;
  for (size_t i = 0; i < image.pixels().size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int{quantize8(static_cast<double>(image.pixels()[i][c]))} -
                             int{quantize8(static_cast<double>(fine.pixels()[i][c]))});
      ASSERT_LE(d, 1) << "pixel " << i << " channel " << c;
      if (d) {
        ++differing;
        break;
      }
    }
  }
  EXPECT_LE(differing, static_cast<int>(image.pixels().size() / 100));
  EXPECT_GT(stats.rays, 0);
  EXPECT_LE(stats.raysAtMinStep, stats.rays / 100);
}

}  // namespace
}  // namespace sw::reference
