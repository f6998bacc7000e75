// "Distributed equals serial" for the shear-warp compositor (docs/architecture.md, "Distributed
// equals serial"): compositeRows() reads only shared immutable state and writes only the rows it is
// given, so compositing the intermediate rows in any partition into ranges, in any order, from any
// number of threads must give the image of one call over all rows bit for bit
// (shear_warp_renderer.h; the MPI compositor relies on it). The oracle is that single call; the
// tolerance is zero (memcmp of the float pixels), and the statistics must add up to the single
// call's, since every counter is per row.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "core/camera_spec.h"
#include "shear_warp_test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {
namespace {

using volume::TransferFunction;
using volume::Volume;

constexpr int kPartitions = 50;

struct Range {
  int first, last;
};

// Partition n of [0, height): 0 is the whole image, 1 every row on its own; the others cut
// at random rows, repeat some cuts (empty ranges) and add empty ranges at the ends.
std::vector<Range> partition(int n, int height, std::mt19937& random) {
  if (n == 0) return {{0, height}};
  std::vector<Range> ranges;
  if (n == 1) {
    for (int y = 0; y < height; ++y) ranges.push_back({y, y + 1});
    return ranges;
  }
  std::uniform_int_distribution<int> row(0, height);
  std::uniform_int_distribution<int> count(1, std::max(1, height / 3));
  std::vector<int> cuts{0, height};
  const int c = count(random);
  for (int i = 0; i < c; ++i) {
    const int cut = row(random);
    cuts.push_back(cut);
    if (i % 4 == 0) cuts.push_back(cut);                      // an empty range
    if (i % 5 == 0 && cut < height) cuts.push_back(cut + 1);  // a single row
  }
  cuts.push_back(0);  // empty first range
  cuts.push_back(height);
  std::sort(cuts.begin(), cuts.end());
  for (size_t i = 0; i + 1 < cuts.size(); ++i) ranges.push_back({cuts[i], cuts[i + 1]});
  return ranges;
}

bool identical(const IntermediateImage& a, const IntermediateImage& b) {
  return a.width() == b.width() && a.height() == b.height() && a.layout() == b.layout() &&
         a.tint() == b.tint() &&
         std::memcmp(a.samples().data(), b.samples().data(), a.samples().size() * sizeof(float)) ==
             0;
}

void expectPartitionInvariance(const std::string& name, const Volume& vol,
                               const TransferFunction& tf, const CameraSpec& camera,
                               Interpolation interpolation) {
  compositor::CompositeOptions base;
  base.interpolation = interpolation;  // early termination at its default 0.99: it fires
  const CompositeOptions options = test::optionsFor(vol, camera, 96, 96, base);
  const ViewPlan plan = test::planFor(vol, camera, 96, 96);
  ShearWarpRenderer renderer(vol, tf);
  for (const Factorization& f : plan.parts) renderer.prepare(f);
  std::mt19937 random(20260613);
  int64_t partitionsRun = 0, samplesInView = 0;
  for (size_t part = 0; part < plan.parts.size(); ++part) {
    const Factorization& f = plan.parts[part];
    CompositeStats wholeStats;
    IntermediateImage whole(f.imageWidth, f.imageHeight, renderer.intermediateLayout(options));
    renderer.compositeRows(f, options, whole, 0, f.imageHeight, &wholeStats);
    samplesInView += wholeStats.samples;
    for (int n = 0; n < kPartitions; ++n) {
      std::vector<Range> ranges = partition(n, f.imageHeight, random);
      std::shuffle(ranges.begin(), ranges.end(), random);
      // Every third partition is composited by several threads at once, each taking every
      // threads-th range of the shuffled list, with its own statistics.
      const int threads = n % 3 == 2 ? 2 + n % 4 : 1;
      IntermediateImage image(f.imageWidth, f.imageHeight, renderer.intermediateLayout(options));
      std::vector<CompositeStats> stats(static_cast<size_t>(threads));
      const auto work = [&](int t) {
        for (size_t r = static_cast<size_t>(t); r < ranges.size();
             r += static_cast<size_t>(threads))
          renderer.compositeRows(f, options, image, ranges[r].first, ranges[r].last,
                                 &stats[static_cast<size_t>(t)]);
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
      work(0);
      for (std::thread& t : pool) t.join();
      CompositeStats total;
      for (const CompositeStats& s : stats) total.add(s);
      ASSERT_TRUE(identical(image, whole))
          << name << " part " << part << ", partition " << n << " (" << ranges.size() << " ranges, "
          << threads << " threads)";
      EXPECT_EQ(total.samples, wholeStats.samples) << name << " partition " << n;
      EXPECT_EQ(total.skippedByRle, wholeStats.skippedByRle) << name << " partition " << n;
      EXPECT_EQ(total.skippedOpaque, wholeStats.skippedOpaque) << name << " partition " << n;
      ++partitionsRun;
    }
  }
  EXPECT_EQ(partitionsRun, kPartitions * static_cast<int64_t>(plan.parts.size()));
  EXPECT_GT(samplesInView, 0) << name << ": nothing composited, nothing compared";
}

CameraSpec perspectiveView() {
  CameraSpec c;
  c.eye = {0.9, 0.7, 2.5};
  return c;
}

CameraSpec parallelView() {
  CameraSpec c;
  c.projection = Projection::kParallel;
  c.eye = {-1.1, 0.6, -2.3};
  c.orthoHeight = 1.6;
  return c;
}

// Eye inside: six pyramids, each composited on its own.
CameraSpec insideView() {
  CameraSpec c;
  c.eye = {0.1, 0.05, 0.2};
  c.fovyDeg = 90.0;
  return c;
}

Volume engine() {
  volume::LoadOptions options;
  options.progress = false;
  return volume::makeSynthetic("engine:64x64x28", options);
}

TransferFunction engineTf() {
  return TransferFunction::parse(
      "0:0:0:0:0,0.2:0:0:0:0,0.5:0.8:0.5:0.3:0.1,0.7:0.9:0.7:0.5:0.3,1:1:1:1:0.8");
}

TEST(Partition, PerspectiveBilinear) {
  expectPartitionInvariance("perspective bilinear", engine(), engineTf(), perspectiveView(),
                            Interpolation::kBilinear);
}

TEST(Partition, PerspectiveNearest) {
  expectPartitionInvariance("perspective nearest", engine(), engineTf(), perspectiveView(),
                            Interpolation::kNearest);
}

TEST(Partition, ParallelBilinear) {
  expectPartitionInvariance("parallel bilinear", engine(), engineTf(), parallelView(),
                            Interpolation::kBilinear);
}

TEST(Partition, ParallelNearest) {
  expectPartitionInvariance("parallel nearest", engine(), engineTf(), parallelView(),
                            Interpolation::kNearest);
}

TEST(Partition, PyramidSplitBilinear) {
  expectPartitionInvariance("inside bilinear", engine(), engineTf(), insideView(),
                            Interpolation::kBilinear);
}

}  // namespace
}  // namespace sw::compositor
