// The pre-integrated slab kernel (slab_kernel.h) against its oracle, the scalar slab loop of
// compositeRows (options.simd = false), on the same views. The kernel reorders no arithmetic
// but one: it samples a stretch's back end at the end's own (i, j), where the oracle takes
// ia + 1 (ib - ia), a position that may differ by a rounding of that sum (about 1e-16 of a
// voxel). The interpolated index then differs by as little, which changes the image only where
// it lands on the other side of a rounding threshold: that one sub-slab end moves by one table
// entry, and so does the next slice's front end, which the kernel takes from its cache. A
// one-entry move changes a slab's mean extinction and colour by at most one entry's step,
// slope / (entries - 1) per channel; allowing two such flips on a ray (four sub-slab ends),
// a pixel may move by up to 4 slope / (entries - 1) (ramp, uint8: 1e-3; the coloured TF
// below: 3.3e-3), the bound on the largest difference. Flips are rare, so the second bound is
// on how many pixels differ by more than a few ulps (2e-6): at most 1 %. A stale or wrong
// cached sample, a wrong clip or a missed exit stretch moves most pixels of the view by far
// more (tried: reading the cache one slice off fails both bounds, dropping the exit stretch
// the first). Measured: equal images on all five views, grey and coloured. The kernel must also
// have taken fewer samples than the oracle (the cache really served the front ends), and the image
// must not depend on the row partition with the kernel on (distributed equals serial).

#include "compositor/slab_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "shear_warp_test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

struct Case {
  std::string name;
  std::string volume;
  CameraSpec camera;
  int sliceSamples = 0;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back(
      {"engine perspective", "engine:128x128x55", test::perspectiveCamera({0.4, 0.3, 2.6})});
  out.push_back(
      {"engine, 3 sub-slabs", "engine:128x128x55", test::perspectiveCamera({0.4, 0.3, 2.6}), 3});
  out.push_back(
      {"marschner-lobb oblique near", "marschner-lobb", test::perspectiveCamera({1.2, 0.4, 0.6})});
  // Rays that start at the near plane and leave through the side faces: the clip and the exit
  // stretch.
  out.push_back({"sphere eye at a face, 120 degrees", "sphere",
                 test::perspectiveCamera({0.05, 0.02, 0.62}, glm::dvec3(0.0), 120.0)});
  out.push_back({"engine eye inside", "engine:128x128x55",
                 test::perspectiveCamera({0.1, 0.05, 0.1}, glm::dvec3(0.0, 0.0, -1.0), 90.0)});
  return out;
}

struct Difference {
  double worst = 0.0;
  int64_t over = 0, pixels = 0;
};

Difference difference(const test::ShearWarpResult& a, const test::ShearWarpResult& b) {
  Difference d;
  for (size_t p = 0; p < a.intermediates.size(); ++p) {
    const std::vector<float>& x = a.intermediates[p].samples();
    const std::vector<float>& y = b.intermediates[p].samples();
    const size_t channels = static_cast<size_t>(a.intermediates[p].channels());
    for (size_t i = 0; i < x.size(); i += channels) {
      double pixel = 0.0;
      for (size_t c = 0; c < channels; ++c)
        pixel = std::max(pixel, static_cast<double>(std::abs(x[i + c] - y[i + c])));
      d.worst = std::max(d.worst, pixel);
      d.over += pixel > 2e-6;
      ++d.pixels;
    }
  }
  return d;
}

// The steepest slope (per unit v) of any channel of the coloured TF below: red 0 -> 1 over
// v in [0, 0.3].
constexpr double kColouredSlope = 1.0 / 0.3;

TEST(SlabKernel, MatchesTheScalarSlabLoop) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const volume::TransferFunction coloured =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:1:0.2:0:0.05,0.7:0.1:0.8:1:0.4,1:1:1:1:0.9");
  for (const Case& c : cases()) {
    const volume::Volume volume = volume::makeSynthetic(c.volume, {});
    for (const volume::TransferFunction* t : {&tf, &coloured}) {
      test::ShearWarpSettings scalar, kernel;
      scalar.options.classification = kernel.options.classification =
          Classification::kPreIntegrated;
      scalar.options.sliceSamples = kernel.options.sliceSamples = c.sliceSamples;
      scalar.options.simd = false;
      const test::ShearWarpResult a = test::renderShearWarp(volume, *t, c.camera, 96, 96, scalar);
      const test::ShearWarpResult b = test::renderShearWarp(volume, *t, c.camera, 96, 96, kernel);
      ASSERT_EQ(a.intermediates.size(), b.intermediates.size());
      const Difference d = difference(a, b);
      const double entries = volume.type() == volume::SampleType::kUint8 ? 4081.0 : 65535.0;
      const double bound = 4.0 * (t == &tf ? 1.0 : kColouredSlope) / (entries - 1.0);
      std::printf(
          "%-34s %s: max |kernel - scalar| %.2e (bound %.1e), %lld of %lld pixels over 2e-6, "
          "samples %lld of the oracle's %lld\n",
          c.name.c_str(), t == &tf ? "grey" : "coloured", d.worst, bound,
          static_cast<long long>(d.over), static_cast<long long>(d.pixels),
          static_cast<long long>(b.stats.samples), static_cast<long long>(a.stats.samples));
      EXPECT_LE(d.worst, bound) << c.name;
      EXPECT_LE(static_cast<double>(d.over), 0.01 * static_cast<double>(d.pixels)) << c.name;
      EXPECT_GT(a.stats.samples, 0) << c.name;
      // One sub-slab a stretch: the oracle samples both ends, the kernel the back end alone
      // wherever the previous slice left its sample; more sub-slabs save one in count + 1.
      EXPECT_LT(static_cast<double>(b.stats.samples),
                (c.sliceSamples > 1 ? 0.9 : 0.7) * static_cast<double>(a.stats.samples))
          << c.name;
    }
  }
}

TEST(SlabKernel, PartitionsStayBitIdentical) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const volume::Volume volume = volume::makeSynthetic("engine:128x128x55", {});
  const CameraSpec c = test::perspectiveCamera({0.4, 0.3, 2.6});
  test::ShearWarpSettings settings;
  settings.options.classification = Classification::kPreIntegrated;
  const test::ShearWarpResult whole = test::renderShearWarp(volume, tf, c, 96, 96, settings);
  for (const int rows : {1, 3, 16}) {
    test::ShearWarpSettings blocks = settings;
    blocks.rowsPerCall = rows;
    const test::ShearWarpResult split = test::renderShearWarp(volume, tf, c, 96, 96, blocks);
    EXPECT_TRUE(whole.intermediate().samples() == split.intermediate().samples()) << rows;
    EXPECT_EQ(whole.stats.samples, split.stats.samples) << rows;
  }
}

}  // namespace
}  // namespace sw::compositor
