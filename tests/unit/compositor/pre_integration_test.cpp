// Slab compositing (docs/shear-warp.md, "Pre-integration and samples between slices"): the
// integral tables against their closed forms, and whole images against the reference ray
// caster, where one sample per slice fails: a volume of eight slices 50 voxels apart
// (spacing 1:1:50), head-on and oblique, and a TF steep against the data. Also: row blocks
// do not change the image.

#include "compositor/pre_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "reference/image_metrics.h"
#include "shear_warp_test_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

using compositor::Classification;
using compositor::PreIntegration;
using compositor::TfTable;

TEST(PreIntegration, EqualEndsGiveTheEntryAndRangesTheirMeans) {
  // Two plateaus: alpha 0.5 grey 0.2 up to v = 0.5, alpha 0.75 white above (a step between
  // two neighbouring entries).
  const volume::TransferFunction tf = volume::TransferFunction::parse(
      "0:0.2:0.2:0.2:0.5,0.5:0.2:0.2:0.2:0.5,0.5001:1:1:1:0.75,1:1:1:1:0.75");
  const TfTable table(tf, 4081);
  const PreIntegration pre(table);
  const PreIntegration::Slab same = pre.slab(1000, 1000);
  EXPECT_EQ(same.extinction, -table.entries[1000].logTransparency);
  EXPECT_EQ(same.colour.x, table.entries[1000].red);
  // 1000 .. 3000 covers entries 1000 .. 2040 at -ln(0.5) (v <= 0.5 is entry 2040) and the
  // 960 above at -ln(0.25); the colour is weighted by extinction, in either order.
  const double low = std::log(2.0), high = std::log(4.0);
  const int lowCount = 2040 - 1000 + 1, highCount = 3000 - 2040;
  const PreIntegration::Slab both = pre.slab(3000, 1000);
  EXPECT_NEAR(both.extinction, (lowCount * low + highCount * high) / (lowCount + highCount), 2e-6);
  EXPECT_NEAR(both.colour.x,
              (lowCount * low * 0.2 + highCount * high * 1.0) / (lowCount * low + highCount * high),
              2e-6);
  EXPECT_EQ(pre.slab(1000, 3000).extinction, both.extinction);
}

TEST(PreIntegration, OpaqueEntriesStayFinite) {
  const TfTable table(volume::TransferFunction::parse("0:1:1:1:1,1:1:1:1:1"), 4081);
  const PreIntegration pre(table);
  EXPECT_EQ(pre.slab(0, 4080).extinction, static_cast<float>(PreIntegration::kMaxExtinction));
  EXPECT_FLOAT_EQ(pre.slab(0, 4080).colour.y, 1.0f);
}

// One visible voxel, (16, 16, 1) of a 32 x 32 x 4 volume with spacing 1:1:5: between two
// slices a ray may move 5 voxels along x and y, so the slab runs of slices 0 and 2 keep the
// cells within 5 of the voxel's (its cells 15 and 16 along i: 10 .. 21), the post runs keep
// only slice 1's, and slice 3 (no neighbour of slice 1) keeps none.
TEST(SlabCompositing, SlabRunsReachAsFarAsARayMovesBetweenSlices) {
  volume::Volume volume(volume::SampleType::kUint8, {32, 32, 4}, glm::dvec3(1.0, 1.0, 5.0));
  volume.samples<uint8_t>()[volume.index(16, 16, 1)] = 255;
  volume.finalize();
  const TfTable table(volume::TransferFunction::parse("0:0:0:0:0,0.5:0:0:0:0,1:1:1:1:1"), 4081);
  const compositor::ClassifiedVolume slabs(volume, table, 2, compositor::RunCriterion::kSlab);
  const compositor::ClassifiedVolume cells(volume, table, 2, compositor::RunCriterion::kCell);
  const auto runsOf = [](const compositor::ClassifiedVolume& c, int64_t k, int64_t j) {
    std::vector<std::pair<uint32_t, uint32_t>> runs;
    for (const compositor::CellRun* r = c.runsBegin(k, j); r != c.runsEnd(k, j); ++r)
      runs.emplace_back(r->begin, r->end);
    return runs;
  };
  using Runs = std::vector<std::pair<uint32_t, uint32_t>>;
  for (const int64_t k : {0, 1, 2}) {
    EXPECT_EQ(runsOf(slabs, k, 16), (Runs{{10, 22}})) << "slice " << k;
    EXPECT_EQ(runsOf(slabs, k, 10), (Runs{{10, 22}})) << "slice " << k;
    EXPECT_TRUE(runsOf(slabs, k, 9).empty()) << "slice " << k;
  }
  EXPECT_TRUE(runsOf(slabs, 3, 16).empty());
  EXPECT_EQ(runsOf(cells, 1, 16), (Runs{{15, 17}}));
  EXPECT_TRUE(runsOf(cells, 2, 16).empty());
}

// 64 x 64 x 8, spacing 1:1:50: an ellipsoid filling the box, value 1 - r; the TF gives it a
// dark, nearly opaque shell (0.15 .. 0.3) around a bright, faint core.
volume::Volume thickSlices() {
  volume::Volume v(volume::SampleType::kUint8, {64, 64, 8}, glm::dvec3(1.0, 1.0, 50.0));
  uint8_t* out = v.samples<uint8_t>();
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const double x = i - 31.5, y = j - 31.5, z = (k - 3.5) * 50.0 * 32.0 / 175.0;
        const double r = std::sqrt(x * x + y * y + z * z) / 32.0;
        *out++ = static_cast<uint8_t>(255.0 * std::clamp(1.0 - r, 0.0, 1.0));
      }
  v.finalize();
  return v;
}

const char* const kShellTf =
    "0:0:0:0:0,0.1:0:0:0:0,0.15:0.1:0.1:0.1:0.9,0.3:0.1:0.1:0.1:0.9,0.35:1:1:1:0.3,1:1:1:1:0.3";

double maskedPsnr(const volume::Volume& volume, const CameraSpec& camera,
                  const compositor::CompositeOptions& options, const Image& reference) {
  test::ShearWarpSettings settings;
  settings.options = options;
  const Image image = test::renderShearWarp(volume, volume::TransferFunction::parse(kShellTf),
                                            camera, 256, 256, settings)
                          .image;
  return reference::compareImages(reference, image).psnrMasked;
}

TEST(SlabCompositing, ThickSlicesFollowTheReference) {
  const volume::Volume volume = thickSlices();
  const volume::TransferFunction tf = volume::TransferFunction::parse(kShellTf);
  // Measured (256 x 256): head-on post 25.1 dB, pre-integrated 52.9, post with 50 samples a
  // slab 52.6; oblique 5.3 (the slices' bright cores as bands), 43.6 and 43.7.
  for (const glm::dvec3 eye : {glm::dvec3(0.0, 0.0, 3.0), glm::dvec3(1.5, 1.0, 2.5)}) {
    SCOPED_TRACE(eye.x);
    const CameraSpec camera = test::perspectiveCamera(eye);
    const Image reference = test::renderReference(volume, tf, camera, 256, 256);
    compositor::CompositeOptions post, pre, samples;
    pre.classification = Classification::kPreIntegrated;
    samples.sliceSamples = 50;
    const double postPsnr = maskedPsnr(volume, camera, post, reference);
    EXPECT_LT(postPsnr, 30.0);
    EXPECT_GT(maskedPsnr(volume, camera, pre, reference), std::max(40.0, postPsnr + 10.0));
    EXPECT_GT(maskedPsnr(volume, camera, samples, reference), std::max(40.0, postPsnr + 10.0));
  }
}

// Where the TF is steep against the data, samples one slice apart step over its features:
// Marschner-Lobb's ripples through a narrow opacity band, from an oblique eye near the
// volume. Measured masked PSNR against the reference (128 x 128): post 38.6 dB,
// pre-integrated 47.7.
TEST(SlabCompositing, PreIntegrationFollowsASteepTransferFunctionCloser) {
  const volume::Volume volume = volume::makeSynthetic("marschner-lobb", volume::LoadOptions{});
  const volume::TransferFunction tf = volume::TransferFunction::ramp();
  const CameraSpec camera = test::perspectiveCamera({1.2, 0.4, 0.6});
  const Image reference = test::renderReference(volume, tf, camera, 128, 128);
  const auto psnr = [&](Classification classification) {
    test::ShearWarpSettings settings;
    settings.options.classification = classification;
    return reference::compareImages(
               reference, test::renderShearWarp(volume, tf, camera, 128, 128, settings).image)
        .psnrMasked;
  };
  const double post = psnr(Classification::kPost), pre = psnr(Classification::kPreIntegrated);
  std::printf("masked PSNR against the reference: post %.1f dB, pre-integrated %.1f dB\n", post,
              pre);
  EXPECT_GT(pre, post + 5.0);
}

TEST(SlabCompositing, RowBlocksGiveTheSameImage) {
  const volume::Volume volume = thickSlices();
  const volume::TransferFunction tf = volume::TransferFunction::parse(kShellTf);
  const CameraSpec camera = test::perspectiveCamera({1.5, 1.0, 2.5});
  test::ShearWarpSettings whole, blocks;
  whole.options.classification = blocks.options.classification = Classification::kPreIntegrated;
  blocks.rowsPerCall = 7;
  const auto a = test::renderShearWarp(volume, tf, camera, 128, 128, whole);
  const auto b = test::renderShearWarp(volume, tf, camera, 128, 128, blocks);
  ASSERT_EQ(a.intermediates.size(), b.intermediates.size());
  for (size_t p = 0; p < a.intermediates.size(); ++p)
    EXPECT_TRUE(a.intermediates[p].samples() == b.intermediates[p].samples());
  EXPECT_GT(a.stats.samples, 0);
}

}  // namespace
}  // namespace sw
