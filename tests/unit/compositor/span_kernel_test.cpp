// The SIMD kernel (span_kernel.h) against its oracle, the scalar loop of compositeRows
// (options.simd = false), on the same views, once for every target the kernel is compiled for
// that this CPU runs (AVX-512, AVX2, SSE4: Highway's SupportedAndGeneratedTargets, each forced
// in turn): the intermediate images may differ only by the kernel's rounding (float sample
// positions, fused products where the target has FMA), a few float ulps per sample, unless an
// interpolated index lands on the other side of a rounding threshold.
// Such a flip moves that one sample by one table entry times the TF's slope, and everything
// behind it by as much again; allowing four flips on one ray, a pixel may move by up to
// 4 slope / (entries - 1) (ramp, uint8: 1e-3; the coloured TF below: 3.3e-3), and that is the
// bound on the largest difference. Flips are rare, so the second bound is on how many pixels
// differ by more than a few ulps (2e-6): at most 1 %. A wrong lane order, a lost lane, a
// wrong weight or a missed link each move most pixels by far more (tried: swapping two lanes
// fails both bounds). Measured: max 1.2e-7 .. 8.6e-5, pixels over 2e-6 printed. The kernel
// must also have done most of the work (it is not silently skipped) with the lane count its
// target has, and the image must not depend on the row partition with the kernel on
// (distributed equals serial), on every target.

#include "compositor/span_kernel.h"

#include <gtest/gtest.h>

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
  double quality = 1.0;  // below 0.5, eight pixels span more than 14 voxels: the gather path
};

std::vector<Case> cases() {
  std::vector<Case> out;
  CameraSpec c;
  c.eye = {0.4, 0.3, 2.6};
  out.push_back({"engine perspective", "engine:128x128x55", c});
  out.push_back({"marschner-lobb perspective", "marschner-lobb", c});
  out.push_back({"engine perspective q = 0.4 (gathers)", "engine:128x128x55", c, 0.4});
  CameraSpec ortho = c;
  ortho.projection = Projection::kParallel;
  ortho.orthoHeight = 1.3;
  out.push_back({"engine parallel", "engine:128x128x55", ortho});
  CameraSpec wide;
  wide.eye = {0.05, 0.02, 0.62};
  wide.fovyDeg = 120.0;
  out.push_back({"sphere eye at a face, 120 degrees", "sphere", wide});
  return out;
}

double maxDifference(const IntermediateImage& a, const IntermediateImage& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.samples().size(); ++i)
    worst = std::max(worst, static_cast<double>(std::abs(a.samples()[i] - b.samples()[i])));
  return worst;
}

int64_t pixelsDifferingBy(const IntermediateImage& a, const IntermediateImage& b, double by) {
  int64_t count = 0;
  const size_t channels = static_cast<size_t>(a.channels());
  for (size_t i = 0; i < a.samples().size(); i += channels) {
    bool differs = false;
    for (size_t c = 0; c < channels; ++c)
      differs =
          differs || static_cast<double>(std::abs(a.samples()[i + c] - b.samples()[i + c])) > by;
    count += differs;
  }
  return count;
}

// The steepest slope (per unit v) of any channel of the coloured TF below: red 0 -> 1 over
// v in [0, 0.3].
constexpr double kColouredSlope = 1.0 / 0.3;

// The lanes each x86 target gives the kernel (CappedTag<float, kSpanMaxLanes>).
int expectedLanes(const std::string& target) {
  if (target == "AVX3" || target == "AVX3_DL") return static_cast<int>(kSpanMaxLanes);
  if (target == "AVX2") return 8;
  // EMU128: clang's sanitizer builds (the fuzz preset) compile Highway's portable 4-lane target.
  if (target == "SSE4" || target == "EMU128") return 4;
  return -1;
}

// Forces one target for the scope, and returns to the CPU's best after it.
class ForcedTarget {
 public:
  explicit ForcedTarget(const SpanTarget& t) { forceSpanKernelTargetForTest(t.bits); }
  ~ForcedTarget() { forceSpanKernelTargetForTest(0); }
  ForcedTarget(const ForcedTarget&) = delete;
  ForcedTarget& operator=(const ForcedTarget&) = delete;
};

TEST(SpanKernel, EveryTargetRunsWithItsLanes) {
  const std::vector<SpanTarget> targets = spanKernelTargets();
  if (targets.empty()) GTEST_SKIP() << "this CPU runs none of the kernel's targets";
  EXPECT_TRUE(spanKernelAvailable());
  EXPECT_EQ(spanKernelLanes(), expectedLanes(targets.front().name));  // the best by default
  for (const SpanTarget& t : targets) {
    const ForcedTarget forced(t);
    EXPECT_TRUE(spanKernelAvailable()) << t.name;
    EXPECT_EQ(spanKernelLanes(), expectedLanes(t.name)) << t.name;
  }
}

TEST(SpanKernel, MatchesTheScalarLoop) {
  const std::vector<SpanTarget> targets = spanKernelTargets();
  if (targets.empty()) GTEST_SKIP() << "this CPU runs none of the kernel's targets";
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const volume::TransferFunction coloured =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:1:0.2:0:0.05,0.7:0.1:0.8:1:0.4,1:1:1:1:0.9");
  for (const Case& c : cases()) {
    const volume::Volume volume = volume::makeSynthetic(c.volume, {});
    for (const volume::TransferFunction* t : {&tf, &coloured}) {
      test::ShearWarpSettings scalar, simd;
      scalar.options.simd = false;
      scalar.quality = simd.quality = c.quality;
      const test::ShearWarpResult a = test::renderShearWarp(volume, *t, c.camera, 96, 96, scalar);
      EXPECT_EQ(a.stats.spanSamples, 0) << c.name;
      const double entries = volume.type() == volume::SampleType::kUint8 ? 4081.0 : 65535.0;
      const double bound = 4.0 * (t == &tf ? 1.0 : kColouredSlope) / (entries - 1.0);
      for (const SpanTarget& target : targets) {
        const ForcedTarget forced(target);
        const test::ShearWarpResult b = test::renderShearWarp(volume, *t, c.camera, 96, 96, simd);
        ASSERT_EQ(a.intermediates.size(), b.intermediates.size());
        double worst = 0.0;
        int64_t over = 0, pixels = 0;
        for (size_t p = 0; p < a.intermediates.size(); ++p) {
          worst = std::max(worst, maxDifference(a.intermediates[p], b.intermediates[p]));
          over += pixelsDifferingBy(a.intermediates[p], b.intermediates[p], 2e-6);
          pixels += static_cast<int64_t>(a.intermediates[p].samples().size() /
                                         a.intermediates[p].channels());
        }
        const double share =
            static_cast<double>(b.stats.spanSamples) / static_cast<double>(b.stats.samples);
        std::printf(
            "%-5s %-36s %-8s: max |simd - scalar| %.2e (bound %.1e), %lld of %lld pixels over "
            "2e-6, kernel took %.0f %% of %lld samples\n",
            target.name, c.name.c_str(), t == &tf ? "grey" : "coloured", worst, bound,
            static_cast<long long>(over), static_cast<long long>(pixels), 100.0 * share,
            static_cast<long long>(b.stats.samples));
        const std::string where = c.name + " on " + target.name;
        EXPECT_LE(worst, bound) << where;
        EXPECT_LE(static_cast<double>(over), 0.01 * static_cast<double>(pixels)) << where;
        EXPECT_GT(share, 0.3) << where;  // the kernel really ran
        EXPECT_EQ(a.stats.samples, b.stats.samples) << where;
      }
    }
  }
}

TEST(SpanKernel, PartitionsStayBitIdentical) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const volume::Volume volume = volume::makeSynthetic("engine:128x128x55", {});
  CameraSpec c;
  c.eye = {0.4, 0.3, 2.6};
  std::vector<SpanTarget> targets = spanKernelTargets();
  targets.insert(targets.begin(), SpanTarget{0, "best"});  // the CPU's best, as users run it
  for (const SpanTarget& target : targets) {
    const ForcedTarget forced(target);
    const test::ShearWarpResult whole = test::renderShearWarp(volume, tf, c, 96, 96);
    for (const int rows : {1, 3, 16}) {
      test::ShearWarpSettings blocks;
      blocks.rowsPerCall = rows;
      const test::ShearWarpResult split = test::renderShearWarp(volume, tf, c, 96, 96, blocks);
      EXPECT_EQ(maxDifference(whole.intermediate(), split.intermediate()), 0.0)
          << rows << " on " << target.name;
      EXPECT_EQ(whole.stats.spanSamples, split.stats.spanSamples) << rows << " on " << target.name;
    }
  }
}

}  // namespace
}  // namespace sw::compositor
