// Tests of the synthetic volumes. Oracles: each volume's defining formula, re-evaluated here
// independently of the generator (the sphere's partial-volume ramp and the ball volume,
// Marschner & Lobb's rho, the constant fog, Shepp-Logan intensity sums at points whose
// containing ellipsoids are worked out by hand). The engine has no closed form: it is checked
// by statistics that any CT-like machine part of its kind must satisfy and by invariances
// (determinism, mirror symmetry, mean density independent of the sampling resolution).
#include "volume/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "volume/engine_phantom.h"
#include "volume/shepp_logan.h"

namespace sw::volume {
namespace {

Volume make(const std::string& spec) { return makeSynthetic(spec, LoadOptions{}); }

struct Expected {
  std::string name;
  Dims dims;
  SampleType type;
};

const std::vector<Expected> kDefaults = {
    {"engine", {256, 256, 110}, SampleType::kUint8},
    {"marschner-lobb", {41, 41, 41}, SampleType::kUint16},
    {"sphere", {64, 64, 64}, SampleType::kUint8},
    {"fog", {64, 64, 64}, SampleType::kUint8},
    {"shepp-logan", {128, 128, 128}, SampleType::kUint8},
};

// The message of the sw::Error that makeSynthetic throws, or a failure if it throws none.
std::string errorOf(const std::string& spec, const LoadOptions& options = LoadOptions{}) {
  try {
    makeSynthetic(spec, options);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no sw::Error for '" << spec << "'";
  return {};
}

TEST(Synthetic, NamesDefaultSizesAndTypes) {
  std::vector<std::string> expectedNames;
  for (const Expected& e : kDefaults) expectedNames.push_back(e.name);
  EXPECT_EQ(syntheticNames(), expectedNames);
  for (const Expected& e : kDefaults) {
    SCOPED_TRACE(e.name);
    const Volume v = make(e.name);
    EXPECT_EQ(v.dims(), e.dims);
    EXPECT_EQ(v.type(), e.type);
    EXPECT_EQ(v.spacing(), glm::dvec3(1.0, 1.0, 1.0));
    EXPECT_EQ(v.info.source, "synthetic:" + e.name + ":" + dimsText(e.dims));
    EXPECT_EQ(v.info.format, "synthetic");
  }
}

TEST(Synthetic, SizeOverride) {
  for (const Expected& e : kDefaults) {
    SCOPED_TRACE(e.name);
    const Volume v = make(e.name + ":9x8x7");
    EXPECT_EQ(v.dims(), (Dims{9, 8, 7}));
    EXPECT_EQ(v.type(), e.type);
    EXPECT_EQ(v.info.source, "synthetic:" + e.name + ":9x8x7");
    // The smallest size is legal too: every generator handles n = 1 on every axis.
    EXPECT_EQ(make(e.name + ":1x1x1").voxelCount(), 1);
  }
}

TEST(Synthetic, SphereGeometryIsCentredWithRadiusFromTheSmallestAxis) {
  const SphereGeometry ball = sphereGeometry({20, 30, 40});
  EXPECT_EQ(ball.centerX, 9.5);
  EXPECT_EQ(ball.centerY, 14.5);
  EXPECT_EQ(ball.centerZ, 19.5);
  EXPECT_EQ(ball.radius, 8.0);
}

// Oracle: value = 255 * clamp(0.5 - d, 0, 1), d the signed distance in voxels to the ball of
// sphereGeometry(). The only tolerance is the uint8 rounding (0.5), plus 1e-6 for the last
// bits of d computed in a different order.
TEST(SyntheticSphere, MatchesThePartialVolumeFormula) {
  for (const std::string spec : {"sphere", "sphere:20x30x40"}) {
    SCOPED_TRACE(spec);
    const Volume v = make(spec);
    const SphereGeometry ball = sphereGeometry(v.dims());
    const uint8_t* s = v.samples<uint8_t>();
    int64_t inside = 0, outside = 0, edge = 0;
    for (int64_t k = 0; k < v.dims().z; ++k)
      for (int64_t j = 0; j < v.dims().y; ++j)
        for (int64_t i = 0; i < v.dims().x; ++i) {
          const double d = std::sqrt(std::pow(static_cast<double>(i) - ball.centerX, 2) +
                                     std::pow(static_cast<double>(j) - ball.centerY, 2) +
                                     std::pow(static_cast<double>(k) - ball.centerZ, 2)) -
                           ball.radius;
          const int value = s[v.index(i, j, k)];
          if (d < -0.5 - 1e-9) {
            ASSERT_EQ(value, 255) << i << "," << j << "," << k;
            ++inside;
          } else if (d > 0.5 + 1e-9) {
            ASSERT_EQ(value, 0) << i << "," << j << "," << k;
            ++outside;
          } else {
            ASSERT_NEAR(value, 255.0 * (0.5 - d), 0.5 + 1e-6) << i << "," << j << "," << k;
            ++edge;
          }
        }
    // All three regions must be exercised for the checks above to mean anything.
    EXPECT_GT(inside, 0);
    EXPECT_GT(outside, 0);
    EXPECT_GT(edge, 0);
  }
}

// Oracle: the ball volume 4/3 pi r^3 (r = 25.6, V = 70276 voxels). The sum of samples/255
// differs from it by (a) the ramp itself: integrating clamp(0.5 - d, 0, 1) over space gives
// V + pi r / 3 (the shell is weighted symmetrically about r, but the outer half has more
// area), 27 voxels = 0.04%; (b) uint8 rounding, at most 0.5/255 on each of the ~4 pi r^2 =
// 8200 edge voxels, 16 voxels = 0.02% even if every error had the same sign; (c) the lattice
// sum of a function with one-voxel ramps versus its integral, much smaller than (a). 0.2%
// (140 voxels) covers the sum of these with margin and still catches a radius off by 0.03
// voxels (3 dr / r = 0.35%).
TEST(SyntheticSphere, SumApproximatesTheBallVolume) {
  const Volume v = make("sphere");
  const uint8_t* s = v.samples<uint8_t>();
  double sum = 0.0;
  for (int64_t n = 0; n < v.voxelCount(); ++n) sum += s[n];
  const double r = sphereGeometry(v.dims()).radius;
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(sum / 255.0, ball, 0.002 * ball);
}

double marschnerLobbRho(double x, double y, double z) {
  const double pi = std::numbers::pi, fM = 6.0, alpha = 0.25;
  const double r = std::sqrt(x * x + y * y);
  return (1.0 - std::sin(pi * z / 2.0) +
          alpha * (1.0 + std::cos(2.0 * pi * fM * std::cos(pi * r / 2.0)))) /
         (2.0 * (1.0 + alpha));
}

// Oracle: the formula of docs/shear-warp.md at voxel centres i -> -1 + 2 i / (n - 1). The
// stored value must be 65535 rho rounded: within 0.5, plus 1e-6 for libm's last bits.
TEST(SyntheticMarschnerLobb, SamplesMatchTheFormula) {
  const Volume v = make("marschner-lobb");
  const uint16_t* s = v.samples<uint16_t>();
  const auto coordinate = [](int64_t i) { return -1.0 + 2.0 * static_cast<double>(i) / 40.0; };
  int64_t lo = 65535, hi = 0;
  for (int64_t k = 0; k < 41; ++k)
    for (int64_t j = 0; j < 41; ++j)
      for (int64_t i = 0; i < 41; ++i) {
        const double expected =
            65535.0 * marschnerLobbRho(coordinate(i), coordinate(j), coordinate(k));
        const uint16_t value = s[v.index(i, j, k)];
        ASSERT_NEAR(value, expected, 0.5 + 1e-6) << i << "," << j << "," << k;
        lo = std::min<int64_t>(lo, value);
        hi = std::max<int64_t>(hi, value);
      }
  // Hand-checked points: on the z axis at z = -1, rho = (1 + 1 + 0.25 * 2) / 2.5 = 1; at the
  // corner (1, 1, 1), r = sqrt 2 and rho = 0.25 (1 + cos(12 pi cos(pi / sqrt 2))) / 2.5.
  EXPECT_EQ(s[v.index(20, 20, 0)], 65535);
  EXPECT_EQ(s[v.index(40, 40, 40)],
            std::lround(65535.0 * 0.1 *
                        (1.0 + std::cos(12.0 * std::numbers::pi *
                                        std::cos(std::numbers::pi / std::sqrt(2.0))))));
  // The signal spans (nearly) the whole uint16 range, as rho spans [0, 1].
  EXPECT_LT(lo, 1000);
  EXPECT_EQ(hi, 65535);
}

TEST(SyntheticFog, EverySampleIs64) {
  for (const std::string spec : {"fog", "fog:17x5x3"}) {
    const Volume v = make(spec);
    const uint8_t* s = v.samples<uint8_t>();
    EXPECT_TRUE(std::all_of(s, s + v.voxelCount(), [](uint8_t x) { return x == 64; })) << spec;
  }
}

struct Histogram {
  std::vector<int64_t> counts = std::vector<int64_t>(256, 0);
  int64_t total = 0;
  double fraction(int lo, int hi) const {
    int64_t n = 0;
    for (int b = lo; b <= hi; ++b) n += counts[static_cast<size_t>(b)];
    return static_cast<double>(n) / static_cast<double>(total);
  }
};

Histogram histogramOf(const Volume& v) {
  Histogram h;
  const uint8_t* s = v.samples<uint8_t>();
  for (int64_t n = 0; n < v.voxelCount(); ++n) ++h.counts[s[n]];
  h.total = v.voxelCount();
  return h;
}

double meanNormalized(const Volume& v) {
  const uint8_t* s = v.samples<uint8_t>();
  double sum = 0.0;
  for (int64_t n = 0; n < v.voxelCount(); ++n) sum += s[n];
  return sum / 255.0 / static_cast<double>(v.voxelCount());
}

// The engine stands in for the GE engine CT, which is about half air (measured here: 56.7%).
// The bounds accept geometry tweaks but not a part that vanished or fills the box. The
// density bands are the nominal levels plus their smooth variation (cast 166 +- 11, steel
// 242 +- 6) with a few levels of margin; between the bands only partial-volume voxels occur.
TEST(SyntheticEngine, AirMaterialLevelsAndPartialVolumeEdges) {
  const Histogram h = histogramOf(make("engine"));
  EXPECT_GE(h.fraction(0, 0), 0.50);
  EXPECT_LE(h.fraction(0, 0), 0.62);
  EXPECT_GE(h.fraction(150, 180), 0.30) << "cast metal";
  EXPECT_GE(h.fraction(230, 255), 0.01) << "steel shafts";
  // Partial-volume edges: a one-voxel shell around ~10^5 voxels of surface, about 2% of the
  // volume; a binary (aliased) volume would have none.
  EXPECT_GE(h.fraction(1, 149), 0.005);
  // The levels are distinct: the gap between them holds only steel edge voxels.
  EXPECT_LE(h.fraction(185, 228), 0.005);
  EXPECT_LE(kEngineCastDensity + 11.0, 180.0);
  EXPECT_GE(kEngineSteelDensity - 6.0, 230.0);
}

TEST(SyntheticEngine, DeterministicAndMirrorSymmetricInX) {
  const Volume a = make("engine");
  const Volume b = make("engine");
  ASSERT_EQ(a.byteSize(), b.byteSize());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
  for (const std::string spec : {"engine", "engine:33x20x9", "engine:128x128x55"}) {
    SCOPED_TRACE(spec);
    const Volume v = make(spec);
    const uint8_t* s = v.samples<uint8_t>();
    const Dims& n = v.dims();
    int64_t asymmetric = 0;
    for (int64_t k = 0; k < n.z; ++k)
      for (int64_t j = 0; j < n.y; ++j)
        for (int64_t i = 0; i < n.x / 2; ++i)
          asymmetric += s[v.index(i, j, k)] != s[v.index(n.x - 1 - i, j, k)];
    EXPECT_EQ(asymmetric, 0);
  }
}

// "The same part at another resolution": partial-volume sampling is an unbiased estimate of
// the material integral (the ramp's average over the sub-voxel position of a surface equals
// the covered fraction), so the mean normalised density hardly depends on the sample counts:
// the leftovers are curvature and edge terms ~(voxel / feature size)^2 and uint8 rounding that
// averages out over ~10^5 edge voxels. Measured differences are ~1e-4 relative; 0.1% would
// still catch a feature lost or a shape stretched by one voxel. 256x256x55 has non-cubic
// voxels in engine units, which takes the normal-direction ramp path.
TEST(SyntheticEngine, OtherSizesSampleTheSamePart) {
  const double reference = meanNormalized(make("engine"));
  for (const std::string spec : {"engine:128x128x55", "engine:256x256x55"}) {
    SCOPED_TRACE(spec);
    const Volume v = make(spec);
    EXPECT_NEAR(meanNormalized(v), reference, 0.001 * reference);
    const Histogram h = histogramOf(v);
    EXPECT_GE(h.fraction(0, 0), 0.50);
    EXPECT_LE(h.fraction(0, 0), 0.62);
  }
  // Very coarse sizes still give a finite part, not a crash or an empty volume.
  const Histogram tiny = histogramOf(make("engine:16x16x7"));
  EXPECT_LT(tiny.fraction(0, 0), 0.9);
  EXPECT_GT(tiny.fraction(0, 0), 0.1);
}

// Oracle: the same fill evaluating the distance field at every voxel. Skipping saturated runs
// is an optimisation that must not change a single byte (cubic and non-cubic voxels, odd
// sizes, the 16x16x7 size where the ramps span most features).
TEST(SyntheticEngine, SkippingSaturatedRunsChangesNothing) {
  for (const Dims dims :
       {Dims{128, 128, 55}, Dims{128, 128, 28}, Dims{33, 20, 9}, Dims{16, 16, 7}}) {
    SCOPED_TRACE(dimsText(dims));
    Volume fast(SampleType::kUint8, dims, glm::dvec3(1.0));
    Volume exact(SampleType::kUint8, dims, glm::dvec3(1.0));
    fillEngine(fast, true);
    fillEngine(exact, false);
    EXPECT_EQ(std::memcmp(fast.data(), exact.data(), fast.byteSize()), 0);
  }
}

// The modified phantom's intensities (Toft 1996): skull 1, brain -0.8, ventricles -0.2,
// small structures +0.1. Which ellipsoids contain each point is worked out by hand below.
TEST(SyntheticSheppLogan, DensityAtKnownPoints) {
  ASSERT_EQ(modifiedSheppLoganEllipsoids().size(), 10u);
  // Origin: inside the skull (1) and the brain (-0.8) only.
  EXPECT_NEAR(sheppLoganDensity({0.0, 0.0, 0.0}), 0.2, 1e-12);
  // Centre of ellipsoid 5 (0, 0.35, -0.15): skull + brain + 0.1.
  EXPECT_NEAR(sheppLoganDensity({0.0, 0.35, -0.15}), 0.3, 1e-12);
  // Centre of the small nose ellipsoid 9 (0, -0.606, 0): 8 and 10 are 0.08 and 0.06 away
  // along x, beyond their x semi-axes (0.046, 0.023).
  EXPECT_NEAR(sheppLoganDensity({0.0, -0.606, 0.0}), 0.3, 1e-12);
  // Between the skull's outer (c = 0.81) and inner (c = 0.78) surfaces on the z axis.
  EXPECT_NEAR(sheppLoganDensity({0.0, 0.0, 0.795}), 1.0, 1e-12);
  EXPECT_EQ(sheppLoganDensity({0.9, 0.9, 0.9}), 0.0);
  // Ventricle 3 (centre (0.22, 0, 0), semi-axes 0.11 x 0.31, Euler phi = -18, psi = 10: a
  // rotation by -8 degrees about z): the point 0.30 along its rotated long axis,
  // (0.22 + 0.30 sin 8deg, 0.30 cos 8deg, 0), is inside it (density 0); without the
  // rotation, or with the opposite sign, the same point lies outside (density 0.2).
  const double a = 8.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(sheppLoganDensity({0.22 + 0.30 * std::sin(a), 0.30 * std::cos(a), 0.0}), 0.0, 1e-12);
}

TEST(SyntheticSheppLogan, VolumeSamplesTheClampedScaledDensity) {
  const Volume v = make("shepp-logan");
  const uint8_t* s = v.samples<uint8_t>();
  // 128 samples: voxels 63 and 64 straddle the centre at -+1/127; (63, 63, 63) is inside the
  // skull and brain only, 255 * 0.2 = 51.
  EXPECT_EQ(s[v.index(63, 63, 63)], 51);
  // An odd size puts a voxel exactly at the origin.
  const Volume odd = make("shepp-logan:65x65x65");
  EXPECT_EQ(odd.samples<uint8_t>()[odd.index(32, 32, 32)], 51);
  // z = -1 + 2 * 114 / 127 = 0.795: in the skull shell, 255.
  EXPECT_EQ(s[v.index(64, 64, 114)], 255);
  // x = +-0.2126, near the centres of the two ventricles: 1 - 0.8 - 0.2 = 0.
  EXPECT_EQ(s[v.index(77, 63, 63)], 0);
  EXPECT_EQ(s[v.index(50, 63, 63)], 0);
  EXPECT_EQ(s[v.index(0, 0, 0)], 0);
  // Every sample is the clamped, scaled density at its voxel centre (0.5: uint8 rounding).
  const auto coordinate = [](int64_t i) { return -1.0 + 2.0 * static_cast<double>(i) / 127.0; };
  for (int64_t k = 0; k < 128; k += 7)
    for (int64_t j = 0; j < 128; j += 3)
      for (int64_t i = 0; i < 128; ++i) {
        const double density =
            std::clamp(sheppLoganDensity({coordinate(i), coordinate(j), coordinate(k)}), 0.0, 1.0);
        ASSERT_NEAR(s[v.index(i, j, k)], 255.0 * density, 0.5 + 1e-6) << i << "," << j << "," << k;
      }
}

TEST(SyntheticErrors, UnknownNameListsTheKnownNames) {
  for (const std::string spec : {"teapot", "", "Engine", "teapot:8x8x8"}) {
    const std::string message = errorOf(spec);
    EXPECT_NE(message.find("synthetic:" + spec), std::string::npos) << message;
    EXPECT_NE(message.find("unknown"), std::string::npos) << message;
    for (const std::string& name : syntheticNames())
      EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(SyntheticErrors, MalformedOrOutOfRangeSizes) {
  for (const std::string spec : {"engine:12x", "engine:", "engine:8x8", "engine:8x8x8x8",
                                 "engine:8x8x8:2", "engine:axbxc", "engine:8x8x-1"}) {
    const std::string message = errorOf(spec);
    EXPECT_NE(message.find("synthetic:" + spec), std::string::npos) << message;
  }
  EXPECT_NE(errorOf("engine:12x").find("NXxNYxNZ"), std::string::npos);
  for (const std::string spec : {"engine:0x10x10", "sphere:10x10x0", "fog:65537x1x1"})
    EXPECT_NE(errorOf(spec).find("[1, 65536]"), std::string::npos) << spec;
}

TEST(SyntheticErrors, SizeOverTheMemoryBudgetFailsBeforeAllocating) {
  LoadOptions small;
  small.memoryBudgetBytes = uint64_t{1} << 20;
  const std::string message = errorOf("fog:1024x1024x1024", small);
  EXPECT_NE(message.find("synthetic:fog"), std::string::npos) << message;
  EXPECT_NE(message.find("memory budget"), std::string::npos) << message;
  // 1024^3 uint16 under the same budget, and 65536^3 (256 TiB) under the default budget:
  // the checks run before any allocation, so these are errors and not bad_alloc.
  EXPECT_NE(errorOf("marschner-lobb:1024x1024x1024", small).find("memory budget"),
            std::string::npos);
  EXPECT_NE(errorOf("fog:65536x65536x65536").find("memory budget"), std::string::npos);
  // Just under the budget is fine: 1 MiB of uint8.
  EXPECT_EQ(makeSynthetic("fog:1024x1024x1", small).voxelCount(), 1 << 20);
}

}  // namespace
}  // namespace sw::volume
