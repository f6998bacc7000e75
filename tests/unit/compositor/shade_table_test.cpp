// The shade table (opacity_tables.h) is built once per thread and view and reused by the
// frame's later row blocks (shear_warp_renderer.cpp, shadeTableFor), kept per thread. Oracle:
// a fresh renderer on a fresh thread (so with no table kept), drawing the same transfer
// function and view. A renderer that
// went through other transfer functions and views must draw bit-identically to it; a table
// kept across a change of transfer function, ray length or hue would not.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/trigonometric.hpp>
#include <string>
#include <thread>
#include <vector>

#include "compositor/shear_warp_renderer.h"
#include "shear_warp_test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

CameraSpec parallelView(double degrees) {
  CameraSpec c;
  const double r = glm::radians(degrees);
  c.eye = {2.6 * std::sin(r), 0.3, 2.6 * std::cos(r)};
  c.projection = Projection::kParallel;
  c.orthoHeight = 1.3;
  return c;
}

IntermediateImage composite(ShearWarpRenderer& renderer, const volume::Volume& volume,
                            const CameraSpec& camera) {
  const Factorization f = test::factorizeView(volume, camera, 64, 64);
  const CompositeOptions options = test::optionsFor(volume, camera, 64, 64, CompositeOptions{});
  return test::compositeAll(renderer, f, options, 7);  // several row blocks: the reuse
}

TEST(ShadeTable, AReusedRendererDrawsWhatAFreshOneDraws) {
  volume::LoadOptions load;
  load.progress = false;
  const volume::Volume volume = volume::makeSynthetic("engine:64x64x28", load);
  // Two grey ramps and one hue (green): each a different table of the same size.
  const std::vector<volume::TransferFunction> tfs = {
      volume::TransferFunction::parse("ramp"),
      volume::TransferFunction::parse("0:0:0:0:0,0.3:0.2:0.2:0.2:0.4,1:1:1:1:0.9"),
      volume::TransferFunction::parse("0:0:0:0:0,1:0:1:0:0.7")};
  // Each transfer function starts with the view the one before ended with, so only the
  // table's generation tells the tables apart; 25 degrees twice: a table kept for a view.
  const std::vector<double> angles = {40.0, 0.0, 25.0, 25.0, 40.0};
  ShearWarpRenderer reused(volume, tfs[0]);
  int compared = 0;
  for (const volume::TransferFunction& tf : tfs) {
    reused.setTransferFunction(tf);
    for (double angle : angles) {
      const CameraSpec camera = parallelView(angle);
      // The reused renderer first, so that what this thread last built was the reused one's.
      const IntermediateImage got = composite(reused, volume, camera);
      IntermediateImage expected;
      std::thread([&] {
        ShearWarpRenderer fresh(volume, tf);
        expected = composite(fresh, volume, camera);
      }).join();
      ASSERT_EQ(got.samples().size(), expected.samples().size());
      EXPECT_EQ(got.samples(), expected.samples())
          << "tf " << compared / 5 << ", " << angle << " degrees";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 15);
}

}  // namespace
}  // namespace sw::compositor
