// The lazy per-axis classification of ShearWarpRenderer (classified_volume.h): only the axes
// that views use are classified and run-length encoded, a cached encoding is reused, and a new
// transfer function drops them all. The oracle is the renderer's own counters of what it built,
// against the principal axes that planView chooses for each view.

#include <gtest/gtest.h>

#include "shear_warp_test_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

TEST(LazyClassification, ClassifiesOnlyTheAxesViewsUseAndRebuildsOnANewTf) {
  const volume::Volume volume = volume::makeSynthetic("sphere:24x20x16", volume::LoadOptions{});
  compositor::ShearWarpRenderer renderer(volume, volume::TransferFunction::ramp());
  EXPECT_EQ(renderer.builtAxes(), 0);
  EXPECT_EQ(renderer.classifiedMemoryBytes(), 0u);
  CameraSpec front;
  front.eye = {0.0, 0.0, 2.8};
  for (const auto& f : test::planFor(volume, front, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1) << "a view along z needs only the z encoding";
  const size_t oneAxis = renderer.classifiedMemoryBytes();
  EXPECT_GT(oneAxis, 0u);
  CameraSpec nearlyFront = front;
  nearlyFront.eye = {0.1, 0.05, 2.8};
  for (const auto& f : test::planFor(volume, nearlyFront, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1) << "the cached encoding is reused";
  CameraSpec side;
  side.projection = Projection::kParallel;
  side.eye = {3.0, 0.1, 0.0};
  for (const auto& f : test::planFor(volume, side, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 2);
  EXPECT_GT(renderer.classifiedMemoryBytes(), oneAxis);
  renderer.setTransferFunction(volume::TransferFunction::parse("0:1:0:0:0,1:1:0:0:0.5"));
  EXPECT_EQ(renderer.builtAxes(), 0) << "a new TF invalidates every encoding";
  for (const auto& f : test::planFor(volume, front, 64, 64).parts) renderer.prepare(f);
  EXPECT_EQ(renderer.builtAxes(), 1);
}

}  // namespace
}  // namespace sw
