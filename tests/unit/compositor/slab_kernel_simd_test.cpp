// The slab kernel's vector path (slab_kernel_simd.h) against its oracle, the same kernel one
// pixel at a time (forceScalarSlabKernelForTest), once for every target it is compiled for that
// this CPU runs (Highway's SupportedAndGeneratedTargets, each forced in turn as
// span_kernel_test does), on slab_kernel_test's views. The bound is zero: every lane does the
// scalar kernel's operations in the same order on the same values (positions in double, the
// slab table from the same double sums, opacity_math.h's polynomial, no fused products), and
// IEEE arithmetic gives each the same result, so the intermediate images must be equal bit for
// bit, and so must the sample counts. Anything else is a bug: a lane given the wrong cache
// entry or a missed exit stretch, or a product the compiler fused (tried: ignoring the cache's
// slice, dropping the exit stretch, a MulAdd in the compositing step and building without
// -ffp-contract=off each fail it; a MulAdd in the bilinear index does not, as an index moves
// the image only where its rounding to an entry flips). The vector path must also have
// composited a stated share of the pixels, so that it is not silently skipped, and any
// partition of the rows must give the same image on every target.

#include "compositor/slab_kernel_simd.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "compositor/slab_kernel.h"
#include "compositor/span_kernel.h"
#include "shear_warp_test_support.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

struct Case {
  std::string name;
  std::string volume;
  CameraSpec camera;
  int sliceSamples = 0;
  bool luminance = true;
  // The least share of the samples the vector path must take: most of a view's rays have one
  // sub-slab and stay inside, except where they start at the near plane or inside the volume
  // (the clip, the lead-in, cache misses at the edges of cell runs: the scalar kernel's).
  double vectorShare = 0.5;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back(
      {"engine perspective", "engine:128x128x55", test::perspectiveCamera({0.4, 0.3, 2.6})});
  out.push_back({"engine perspective, one sub-slab asked", "engine:128x128x55",
                 test::perspectiveCamera({0.4, 0.3, 2.6}), 1});
  out.push_back({"engine perspective, RGBA", "engine:128x128x55",
                 test::perspectiveCamera({0.4, 0.3, 2.6}), 0, false});
  out.push_back(
      {"marschner-lobb oblique near", "marschner-lobb", test::perspectiveCamera({1.2, 0.4, 0.6})});
  out.push_back({"sphere eye at a face, 120 degrees", "sphere",
                 test::perspectiveCamera({0.05, 0.02, 0.62}, glm::dvec3(0.0), 120.0), 0, true,
                 0.1});
  out.push_back({"engine eye inside", "engine:128x128x55",
                 test::perspectiveCamera({0.1, 0.05, 0.1}, glm::dvec3(0.0, 0.0, -1.0), 90.0), 0,
                 true, 0.1});
  return out;
}

// Forces one target for the scope (Highway's choice is global: the span kernel's hook serves
// both kernels), and returns to the CPU's best after it.
class ForcedTarget {
 public:
  explicit ForcedTarget(int64_t bits) { forceSpanKernelTargetForTest(bits); }
  ~ForcedTarget() { forceSpanKernelTargetForTest(0); }
  ForcedTarget(const ForcedTarget&) = delete;
  ForcedTarget& operator=(const ForcedTarget&) = delete;
};

class ScalarSlabKernel {
 public:
  ScalarSlabKernel() { forceScalarSlabKernelForTest(true); }
  ~ScalarSlabKernel() { forceScalarSlabKernelForTest(false); }
  ScalarSlabKernel(const ScalarSlabKernel&) = delete;
  ScalarSlabKernel& operator=(const ScalarSlabKernel&) = delete;
};

int expectedLanes(const std::string& target) {
  if (target == "AVX3" || target == "AVX3_DL") return 16;
  if (target == "AVX2") return 8;
  if (target == "SSE4" || target == "EMU128") return 4;  // EMU128: clang's sanitizer builds
  return -1;
}

bool sameImages(const test::ShearWarpResult& a, const test::ShearWarpResult& b) {
  if (a.intermediates.size() != b.intermediates.size()) return false;
  for (size_t p = 0; p < a.intermediates.size(); ++p)
    if (a.intermediates[p].samples() != b.intermediates[p].samples()) return false;
  return true;
}

test::ShearWarpSettings settingsOf(const Case& c) {
  test::ShearWarpSettings s;
  s.options.classification = Classification::kPreIntegrated;
  s.options.sliceSamples = c.sliceSamples;
  s.options.luminance = c.luminance;
  return s;
}

TEST(SlabKernelSimd, EveryTargetRunsWithItsLanes) {
  const std::vector<SpanTarget> targets = spanKernelTargets();
  if (targets.empty()) GTEST_SKIP() << "this CPU runs none of the kernel's targets";
  EXPECT_EQ(slabWindowLanes(), expectedLanes(targets.front().name));
  for (const SpanTarget& t : targets) {
    const ForcedTarget forced(t.bits);
    EXPECT_NE(slabWindowKernel(), nullptr) << t.name;
    EXPECT_EQ(slabWindowLanes(), expectedLanes(t.name)) << t.name;
  }
}

TEST(SlabKernelSimd, EveryTargetMatchesTheScalarKernelBitForBit) {
  const std::vector<SpanTarget> targets = spanKernelTargets();
  if (targets.empty()) GTEST_SKIP() << "this CPU runs none of the kernel's targets";
  const volume::TransferFunction grey = volume::TransferFunction::parse("ramp");
  const volume::TransferFunction coloured =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:1:0.2:0:0.05,0.7:0.1:0.8:1:0.4,1:1:1:1:0.9");
  for (const Case& c : cases()) {
    const volume::Volume volume = volume::makeSynthetic(c.volume, {});
    for (const volume::TransferFunction* tf : {&grey, &coloured}) {
      const test::ShearWarpSettings settings = settingsOf(c);
      test::ShearWarpResult scalar;
      {
        const ScalarSlabKernel oracle;
        scalar = test::renderShearWarp(volume, *tf, c.camera, 96, 96, settings);
      }
      for (const SpanTarget& target : targets) {
        const ForcedTarget forced(target.bits);
        slabVectorPixelsForTest();
        const test::ShearWarpResult simd =
            test::renderShearWarp(volume, *tf, c.camera, 96, 96, settings);
        const int64_t vectorPixels = slabVectorPixelsForTest();
        const double share =
            static_cast<double>(vectorPixels) / static_cast<double>(simd.stats.samples);
        const std::string where =
            c.name + (tf == &grey ? " grey" : " coloured") + " on " + target.name;
        std::printf("%-52s: equal %d, vector path took %.0f %% of %lld samples\n", where.c_str(),
                    sameImages(scalar, simd) ? 1 : 0, 100.0 * share,
                    static_cast<long long>(simd.stats.samples));
        EXPECT_TRUE(sameImages(scalar, simd)) << where;
        EXPECT_EQ(scalar.stats.samples, simd.stats.samples) << where;
        EXPECT_GT(share, c.vectorShare) << where;
      }
    }
  }
}

TEST(SlabKernelSimd, PartitionsStayBitIdenticalOnEveryTarget) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const volume::Volume volume = volume::makeSynthetic("engine:128x128x55", {});
  const CameraSpec camera = test::perspectiveCamera({0.4, 0.3, 2.6});
  std::vector<SpanTarget> targets = spanKernelTargets();
  targets.insert(targets.begin(), SpanTarget{0, "best"});
  test::ShearWarpSettings settings;
  settings.options.classification = Classification::kPreIntegrated;
  for (const SpanTarget& target : targets) {
    const ForcedTarget forced(target.bits);
    const test::ShearWarpResult whole = test::renderShearWarp(volume, tf, camera, 96, 96, settings);
    for (const int rows : {1, 3, 16}) {
      test::ShearWarpSettings blocks = settings;
      blocks.rowsPerCall = rows;
      const test::ShearWarpResult split = test::renderShearWarp(volume, tf, camera, 96, 96, blocks);
      EXPECT_TRUE(sameImages(whole, split)) << rows << " on " << target.name;
      EXPECT_EQ(whole.stats.samples, split.stats.samples) << rows << " on " << target.name;
    }
  }
}

}  // namespace
}  // namespace sw::compositor
