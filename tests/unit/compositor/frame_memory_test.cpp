// The memory a frame is checked for before it allocates (compositor/frame_memory.h).
// Oracles: ClassifiedVolume::memoryBound against the classified copy's own measured size
// (memoryBytes), equal for a volume built to reach the bound and never below it otherwise;
// the intermediate limits and the budget against sizes worked out by hand from the plan.

#include "compositor/frame_memory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "compositor/frame_renderer.h"
#include "core/error.h"
#include "test_support.h"
#include "volume/synthetic.h"

namespace sw::compositor {
namespace {

using ::testing::HasSubstr;

// Visible only around v = 0.5: a cell is visible exactly when its corners are 0 and 255.
volume::TransferFunction middleOnly() {
  return volume::TransferFunction::parse(
      "0:0:0:0:0,0.4:0:0:0:0,0.5:1:1:1:0.5,0.6:0:0:0:0,1:0:0:0:0");
}

// x = 0, 255, 255, 0, 0, 255, 255, ...: cells along x alternate visible (0..255) and
// transparent (255..255, 0..0), starting visible: the most runs a row can have.
volume::Volume alternatingColumns(const volume::Dims& dims) {
  volume::Volume v(volume::SampleType::kUint8, dims, glm::dvec3(1.0));
  uint8_t* s = v.samples<uint8_t>();
  for (int64_t n = 0; n < v.voxelCount(); ++n) s[n] = (n % dims.x + 1) / 2 % 2 ? 255 : 0;
  v.finalize();
  return v;
}

TEST(ClassifiedMemoryBound, IsReachedByAVolumeWithTheMostRuns) {
  // Along z the rows run along x (i = x), so every second cell opens a run; 9 samples a row
  // give 8 cells and 4 runs, an odd count 10 gives 9 cells and 5 runs (the rounding up).
  for (const int64_t nx : {9, 10}) {
    const volume::Dims dims{nx, 6, 5};
    const volume::Volume v = alternatingColumns(dims);
    const TfTable table(middleOnly(), tableSizeFor(v.type()));
    const ClassifiedVolume classified(v, table, 2);
    EXPECT_EQ(classified.memoryBytes(), ClassifiedVolume::memoryBound(dims, 2)) << nx;
  }
}

TEST(ClassifiedMemoryBound, IsNeverBelowTheMeasuredSize) {
  const volume::Dims dims{9, 6, 5};
  const volume::Volume columns = alternatingColumns(dims);
  const volume::Volume fog = volume::makeSynthetic("fog:7x4x3", {});
  const TfTable columnTable(middleOnly(), tableSizeFor(columns.type()));
  const TfTable fogTable(volume::TransferFunction::ramp(), tableSizeFor(fog.type()));
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LE(ClassifiedVolume(columns, columnTable, axis).memoryBytes(),
              ClassifiedVolume::memoryBound(dims, axis));
    EXPECT_LE(ClassifiedVolume(fog, fogTable, axis).memoryBytes(),
              ClassifiedVolume::memoryBound(fog.dims(), axis));
  }
  // Samples, padding and row starts alone for a one-cell-row volume: (2 + 32) * 2 bytes
  // (kRowReadPadding: the span kernel's corner loads), 2 row starts of 8 bytes, one run of 8.
  static_assert(kRowReadPadding == 32);
  EXPECT_EQ(ClassifiedVolume::memoryBound({2, 1, 1}, 2), 68u + 16u + 8u);
}

TEST(ClassifiedMemoryBound, SaturatesInsteadOfWrapping) {
  const int64_t side = int64_t{1} << 31;
  EXPECT_EQ(ClassifiedVolume::memoryBound({side, side, side}, 0), UINT64_MAX);
}

// A 64x64x1 plate seen straight along z at quality 1 has a 64x64 intermediate image.
FrameSettings plateSettings(double quality, uint64_t budget) {
  FrameSettings s;
  s.width = s.height = 32;
  s.quality = quality;
  s.memoryBudgetBytes = budget;
  return s;
}

TEST(FrameMemory, AnIntermediateImageOverTheLimitIsRefusedBeforeClassifying) {
  // 64 voxels at quality 300 is about 19200 pixels a side, over 16384.
  const volume::Volume plate = volume::makeSynthetic("fog:64x64x1", {});
  ShearWarpRenderer renderer(plate, volume::TransferFunction::ramp());
  FrameBuffers buffers;
  const std::string error =
      test::errorOf([&] { renderFrame(renderer, CameraSpec{}, plateSettings(300.0, 0), buffers); });
  EXPECT_THAT(error, HasSubstr("per side; lower the quality (now 300)"));
  EXPECT_EQ(renderer.builtAxes(), 0);
  EXPECT_TRUE(buffers.intermediate.empty());
  EXPECT_NO_THROW(renderFrame(renderer, CameraSpec{}, plateSettings(1.0, 0), buffers));
}

TEST(FrameMemory, TheBudgetCountsEverythingTheFrameHoldsAndNamesIt) {
  const volume::Volume plate = volume::makeSynthetic("fog:64x64x1", {});
  ShearWarpRenderer renderer(plate, volume::TransferFunction::ramp());
  FrameBuffers buffers;
  // Found from the items themselves and then checked piece by piece by hand below: one
  // byte under their sum is refused, the sum itself renders.
  const FramePlan plan =
      planFrame(viewSpecOf(CameraSpec{}, 32, 32), plate.dims(), plate.spacing(), 1.0);
  ASSERT_EQ(plan.plan.parts.size(), 1u);
  const Factorization& f = plan.plan.parts[0];
  const std::vector<volume::MemoryItem> items =
      frameMemoryItems(renderer, plan.plan, PixelLayout::kLuminanceAlpha, 32, 32);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_EQ(items[0].bytes, plate.byteSize());
  EXPECT_EQ(items[1].bytes, ClassifiedVolume::memoryBound(plate.dims(), f.principalAxis));
  EXPECT_EQ(items[2].bytes, renderer.tableMemoryBytes() + OpacityTables::kMemoryBudget);
  EXPECT_EQ(items[3].bytes, uint64_t(f.imageWidth) * uint64_t(f.imageHeight) * 2 * 4);
  EXPECT_EQ(items[4].bytes, 32u * 32u * 16u);  // RGBA floats
  uint64_t total = 0;
  for (const auto& item : items) total += item.bytes;
  const std::string error = test::errorOf(
      [&] { renderFrame(renderer, CameraSpec{}, plateSettings(1.0, total - 1), buffers); });
  EXPECT_THAT(error, HasSubstr("1 B more than the memory budget"));
  EXPECT_THAT(error, HasSubstr("its classified copy for views along z (at most)"));
  EXPECT_THAT(error, HasSubstr("intermediate image " + std::to_string(f.imageWidth) + "x"));
  EXPECT_EQ(renderer.builtAxes(), 0);
  EXPECT_NO_THROW(renderFrame(renderer, CameraSpec{}, plateSettings(1.0, total), buffers));
  // Built, the copy counts at its measured size, which is below the bound.
  EXPECT_LT(frameMemoryItems(renderer, plan.plan, PixelLayout::kLuminanceAlpha, 32, 32)[1].bytes,
            items[1].bytes);
}

// Pre-integration builds its own classified copy (the slab runs) and the integral tables:
// the budget counts them before the frame builds them, and the post copy once it exists.
TEST(FrameMemory, PreIntegrationCountsItsSlabCopyAndItsTables) {
  const volume::Volume plate = volume::makeSynthetic("fog:64x64x1", {});
  ShearWarpRenderer renderer(plate, volume::TransferFunction::ramp());
  const FramePlan plan =
      planFrame(viewSpecOf(CameraSpec{}, 32, 32), plate.dims(), plate.spacing(), 1.0);
  const int axis = plan.plan.parts[0].principalAxis;
  CompositeOptions pre;
  pre.classification = Classification::kPreIntegrated;
  const std::vector<volume::MemoryItem> items =
      frameMemoryItems(renderer, plan.plan, PixelLayout::kLuminanceAlpha, 32, 32, pre);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_THAT(items[1].what, HasSubstr("slab runs (at most)"));
  EXPECT_EQ(items[1].bytes, ClassifiedVolume::memoryBound(plate.dims(), axis));
  // Its tables: prefix sums over the TF table's entries (the NaN entry is not summed).
  const size_t preTables =
      PreIntegration::memoryBytesFor(static_cast<size_t>(renderer.tableEntries()));
  EXPECT_EQ(items[2].bytes, renderer.tableMemoryBytes() + OpacityTables::kMemoryBudget + preTables);
  // Both copies built: both counted at their size, the tables at theirs (counted once).
  renderer.prepare(plan.plan.parts[0]);
  renderer.prepare(plan.plan.parts[0], pre);
  const std::vector<volume::MemoryItem> built =
      frameMemoryItems(renderer, plan.plan, PixelLayout::kLuminanceAlpha, 32, 32, pre);
  ASSERT_EQ(built.size(), 6u);
  EXPECT_EQ(built[1].bytes, renderer.classifiedAxis(axis)->memoryBytes());
  EXPECT_EQ(built[2].bytes, renderer.classifiedAxis(axis, true)->memoryBytes());
  EXPECT_EQ(built[3].bytes, items[2].bytes);  // the estimate is the built tables' size
}

}  // namespace
}  // namespace sw::compositor
