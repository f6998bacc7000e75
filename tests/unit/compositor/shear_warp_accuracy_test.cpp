// Shear-warp's final image against the reference ray caster (src/reference), the contract's
// literal renderer: exact ray-box clipping, trilinear post-classification, midpoint samples
// refined until the 8-bit pixel settles, compositing in double. The two share no rendering
// code, so the difference measures shear-warp's approximation error (docs/shear-warp.md,
// "Accuracy"), not bugs, which slice_oracle_test.cpp excludes to ~1e-6 on the intermediate
// image:
// - samples only where rays cross slices (one per voxel along the principal axis, stretched
//   by 1/cos of the ray's angle to it), integrated by the trapezoid rule, where the reference
//   takes its settled midpoint sum;
// - the intermediate image's resolution: q = 1 puts one ray per voxel on the front slice
//   and fewer behind it in perspective (a_k = q / (1 + sW k) < q), while the screen here
//   has ~1.7 to 2.6 pixels per voxel;
// - the warp's bilinear reconstruction of the screen from those rays.
// Metrics (reference/image_metrics.h): PSNR over every pixel, PSNR masked to what either
// renderer drew (alpha > 0.01), SSIM on luminance. Every threshold below was measured first
// (the tests print the measured values) and set 1.5 to 2 dB below it, SSIM at 1.3 times the
// measured 1 - SSIM: a regression guard with room for compiler and platform rounding, not a
// statement of what shear-warp should reach.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "reference/image_metrics.h"
#include "shear_warp_test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"
#include "volume/volume_loader.h"

namespace sw::compositor {
namespace {

using reference::ImageComparison;
using volume::Dims;
using volume::SampleType;
using volume::TransferFunction;
using volume::Volume;

constexpr int kSize = 128;

volume::LoadOptions quiet() {
  volume::LoadOptions o;
  o.progress = false;
  return o;
}

Volume synthetic(const std::string& spec) { return volume::makeSynthetic(spec, quiet()); }

CameraSpec perspectiveAt(glm::dvec3 eye, double fovy = 30.0) {
  CameraSpec c;
  c.eye = eye;
  c.fovyDeg = fovy;
  return c;
}

// Half extents of the rendered domain (box of voxel centres), world units.
glm::dvec3 domainHalf(const Volume& v) {
  const glm::dvec3 n(static_cast<double>(v.dims().x), static_cast<double>(v.dims().y),
                     static_cast<double>(v.dims().z));
  return (n - 1.0) * v.spacing() * v.worldScale() / 2.0;
}

// A generic direction (no axis ties, ~21 degrees off +z).
const glm::dvec3 kDirection = glm::normalize(glm::dvec3(0.35, 0.25, 1.0));

struct View {
  const char* name;
  CameraSpec camera;
};

// The six views every volume is measured in.
//   perspective: eye 2.8 volume lengths away, fovy 30.
//   parallel:    the same frame, view height 1.5 (what fovy 30 spans at 2.8).
//   at a face:   eye 0.02 world units outside the +z face, fovy 90, looking at the centre;
//                the face corners lie in other pyramids of the eye: planView splits.
//   inside:      eye inside the domain, fovy 90: the six-pyramid split.
//   diagonal:    eye at (d, d, d), the exact three-way axis tie; the corners fall in three
//                pyramids, so planView splits it there (3 parts, all finite).
//   fov 150:     eye 0.9 from the centre (0.4 from the face), fovy 150.
std::vector<View> standardViews(const Volume& v) {
  const double d = 2.8 / std::sqrt(3.0);
  return {{"perspective", perspectiveAt(2.8 * kDirection)},
          {"parallel",
           [] {
             CameraSpec c;
             c.projection = Projection::kParallel;
             c.eye = 2.8 * kDirection;
             c.orthoHeight = 1.5;
             return c;
           }()},
          {"at a face", perspectiveAt({0.1, 0.05, domainHalf(v).z + 0.02}, 90.0)},
          {"inside", perspectiveAt({0.1, 0.05, 0.2}, 90.0)},
          {"diagonal", perspectiveAt({d, d, d})},
          {"fov 150", perspectiveAt({0.25, 0.2, 0.85}, 150.0)}};
}

struct Expected {
  double psnr, psnrMasked, ssim;
};

struct Measured {
  ImageComparison metrics;
  int64_t nonFinite = 0;  // shear-warp pixels with a NaN or infinite channel
};

bool isFinite(const glm::vec4& p) {
  return std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
}

Measured measure(const std::string& volumeName, const Volume& v, const TransferFunction& tf,
                 const View& view, int size = kSize, double quality = 1.0) {
  test::ShearWarpSettings settings;
  settings.quality = quality;
  const auto start = std::chrono::steady_clock::now();
  const test::ShearWarpResult sw = test::renderShearWarp(v, tf, view.camera, size, size, settings);
  const auto middle = std::chrono::steady_clock::now();
  const Image reference = test::renderReference(v, tf, view.camera, size, size);
  const auto end = std::chrono::steady_clock::now();
  const ImageComparison m = reference::compareImages(sw.image, reference);
  std::printf(
      "ShearWarpAccuracy %-18s %-11s q=%-4g %zu part(s): PSNR %6.2f dB, masked %6.2f dB "
      "(%5lld px), SSIM %.4f, RMSE %.5f, max 8-bit diff %3d  [shear-warp %.0f ms, "
      "reference %.0f ms]\n",
      volumeName.c_str(), view.name, quality, sw.plan.parts.size(), m.psnr, m.psnrMasked,
      static_cast<long long>(m.maskedPixels), m.ssim, m.rmse, m.maxChannelDifference8,
      std::chrono::duration<double, std::milli>(middle - start).count(),
      std::chrono::duration<double, std::milli>(end - middle).count());
  Measured result{m};
  for (const glm::vec4& p : sw.image.pixels()) result.nonFinite += !isFinite(p);
  return result;
}

void expectAccuracy(const std::string& volumeName, const Volume& v, const TransferFunction& tf,
                    const View& view, const Expected& want, int size = kSize,
                    double quality = 1.0) {
  const Measured measured = measure(volumeName, v, tf, view, size, quality);
  const ImageComparison& m = measured.metrics;
  EXPECT_EQ(measured.nonFinite, 0) << volumeName << " " << view.name;
  EXPECT_GE(m.psnr, want.psnr) << volumeName << " " << view.name;
  EXPECT_GE(m.psnrMasked, want.psnrMasked) << volumeName << " " << view.name;
  EXPECT_GE(m.ssim, want.ssim) << volumeName << " " << view.name;
  EXPECT_GT(m.maskedPixels, 0) << volumeName << " " << view.name;
}

void expectAllViews(const std::string& volumeName, const Volume& v, const TransferFunction& tf,
                    const std::vector<Expected>& want) {
  const std::vector<View> views = standardViews(v);
  ASSERT_EQ(views.size(), want.size());
  for (size_t n = 0; n < views.size(); ++n) expectAccuracy(volumeName, v, tf, views[n], want[n]);
}

// Semi-transparent TFs: rays keep a visible transmittance, so every slice's sampling error
// reaches the pixel (an opaque TF would hide most of the volume behind its first surface).
TransferFunction marschnerLobbTf() {
  return TransferFunction::parse("0:0:0:0:0,0.3:0.2:0.4:0.9:0.02,0.6:1:0.8:0.3:0.12,1:1:1:1:0.3");
}
TransferFunction engineTf() {
  return TransferFunction::parse(
      "0:0:0:0:0,0.2:0:0:0:0,0.5:0.8:0.5:0.3:0.03,0.7:0.9:0.7:0.5:0.08,1:1:1:1:0.35");
}
TransferFunction sphereTf() {
  return TransferFunction::parse(
      "0:0:0:0:0,0.2:0.2:0.3:0.8:0.02,0.6:1:0.7:0.4:0.1,1:1:0.9:0.8:0.2");
}
// brainsmall.den: air 0-15, tissue ~40-110 (v 0.16-0.43), little above.
TransferFunction brainTf() {
  return TransferFunction::parse(
      "0:0:0:0:0,0.12:0:0:0:0,0.25:0.9:0.6:0.5:0.05,0.45:1:0.9:0.8:0.3,1:1:1:1:0.6");
}

// Marschner-Lobb at 41^3 is the hard case by design: its radial frequency reaches 0.47
// cycles per voxel at the rim, just under the grid's Nyquist limit, so any ray spacing over
// one voxel aliases. In perspective the back slices get a_k = 0.74 rays per voxel (eye 2.8
// away): measured 25.94 dB against 35.23 dB in parallel projection (one ray per voxel on
// every slice); at q = 1.4 (back slices at ~1 ray per voxel) perspective measures 30.5 dB,
// and with the eye 1000 lengths away 35.9 dB, the parallel value. The split views (at a
// face, inside) see a magnified part of the volume, whose error is mostly the smooth z
// trend; the 150-degree view shows the volume small, most pixels background.
// Measured: perspective 25.94 / 24.09 / 0.9325, parallel 35.23 / 33.26 / 0.9736,
// at a face 40.13 / 40.13 / 0.9907, inside 43.71 / 43.71 / 0.9983,
// diagonal 30.51 / 29.24 / 0.9558, fov 150 52.77 / 42.12 / 0.9993 (PSNR / masked / SSIM).
TEST(ShearWarpAccuracy, MarschnerLobb) {
  expectAllViews("marschner-lobb", synthetic("marschner-lobb"), marschnerLobbTf(),
                 {{24.0, 22.5, 0.912},
                  {33.5, 31.5, 0.965},
                  {38.5, 38.5, 0.987},
                  {42.0, 42.0, 0.997},
                  {29.0, 27.5, 0.942},
                  {51.0, 40.5, 0.999}});
}

// The engine at the paper's small size: sharp partial-volume edges over one voxel, where
// slice sampling (one sample per voxel along the ray) and the bilinear warp blur the
// outline; the interior is smooth. Measured: perspective 41.60 / 36.70 / 0.9952,
// parallel 42.53 / 37.72 / 0.9964, at a face 40.35 / 40.35 / 0.9849,
// inside 43.93 / 43.93 / 0.9926, diagonal 43.06 / 37.91 / 0.9948,
// fov 150 55.96 / 38.10 / 0.9999.
TEST(ShearWarpAccuracy, Engine) {
  expectAllViews("engine:128x128x55", synthetic("engine:128x128x55"), engineTf(),
                 {{40.0, 35.0, 0.993},
                  {41.0, 36.0, 0.995},
                  {38.5, 38.5, 0.980},
                  {42.0, 42.0, 0.990},
                  {41.5, 36.0, 0.993},
                  {54.0, 36.5, 0.999}});
}

// The sphere's one-voxel edge ramp is its only feature: the error sits on the silhouette,
// where q = 1 gives one ray per voxel for ~2 screen pixels per voxel. Measured:
// perspective 37.02 / 31.06 / 0.9924, parallel 40.09 / 34.00 / 0.9962,
// at a face 37.58 / 37.53 / 0.9927, inside 42.45 / 42.45 / 0.9998,
// diagonal 35.94 / 30.00 / 0.9889, fov 150 50.55 / 32.47 / 0.9998.
TEST(ShearWarpAccuracy, Sphere) {
  expectAllViews("sphere", synthetic("sphere"), sphereTf(),
                 {{35.5, 29.5, 0.990},
                  {38.5, 32.5, 0.995},
                  {36.0, 36.0, 0.990},
                  {40.5, 40.5, 0.999},
                  {34.0, 28.5, 0.985},
                  {49.0, 30.5, 0.999}});
}

// Real MRI (VolPack's example head, 128x128x84): noisy voxels, so the in-slice bilinear
// interpolation and slice sampling differ from trilinear midpoint sampling everywhere; up
// close (at a face) the few rays of the front slices are magnified most. Measured:
// perspective 42.94 / 35.00 / 0.9968, parallel 43.22 / 35.20 / 0.9972,
// at a face 33.73 / 33.73 / 0.9738, inside 39.62 / 39.62 / 0.9868,
// diagonal 41.01 / 33.34 / 0.9952, fov 150 51.92 / 31.70 / 0.9999.
TEST(ShearWarpAccuracy, Brainsmall) {
  // A missing file fails: the real-data check must not silently vanish.
  ASSERT_TRUE(std::filesystem::exists(SW_BRAINSMALL_DEN))
      << SW_BRAINSMALL_DEN
      << " is missing: install the Debian package libvolpack1-dev (tools/install-deps.sh)";
  expectAllViews("brainsmall.den", volume::loadVolume(SW_BRAINSMALL_DEN, quiet()), brainTf(),
                 {{41.0, 33.5, 0.995},
                  {41.5, 33.5, 0.996},
                  {32.0, 32.0, 0.965},
                  {38.0, 38.0, 0.982},
                  {39.5, 31.5, 0.993},
                  {50.0, 30.0, 0.999}});
}

// The single-axis factorization accepts an eye outside the slab of its principal axis, even
// 0.02 from a face (capping the front slice's magnification), and refuses an eye between its
// slices, naming the remedy; planView (what every test here renders through) splits such
// views into pyramids.
TEST(ShearWarpAccuracy, SingleAxisFactorizationAndThePyramidSplit) {
  const Volume v = synthetic("sphere");
  const CameraSpec atFace = standardViews(v)[2].camera;
  Factorization f;
  ASSERT_NO_THROW(f = test::factorizeView(v, atFace, kSize, kSize));
  EXPECT_EQ(f.principalAxis, 2);
  EXPECT_TRUE(std::isfinite(f.sliceScale(0.0)));
  EXPECT_GT(test::planFor(v, atFace, kSize, kSize).parts.size(), 1u);
  const CameraSpec inside = standardViews(v)[3].camera;
  try {
    test::factorizeView(v, inside, kSize, kSize);
    ADD_FAILURE() << "factorize() accepted an eye inside the volume";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pyramid split"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::planFor(v, inside, kSize, kSize).parts.size(), 6u);
}

// Every pixel of `image` is exactly `want`, bit for bit.
int64_t pixelsDiffering(const Image& image, const glm::vec4& want) {
  int64_t n = 0;
  for (const glm::vec4& p : image.pixels()) n += std::memcmp(&p, &want, sizeof p) != 0;
  return n;
}

// Fully opaque above a step at v = 0.45 (ln(1 - a) = -inf in the table), one colour: the
// picture is the silhouette of the first surface. No NaN may come from 0 * inf or
// log(1 - 1), and every intermediate pixel is exactly transparent or exactly opaque (its
// first opaque sample takes all the remaining transmittance). Against the reference, the
// error is the silhouette only: a ray grazing the surface meets the v >= 0.45 shell between
// two slices and misses it, where the reference's fine steps find it, so shear-warp's
// silhouettes are thinner by up to a slice (max 8-bit differences of 213-251 on edge pixels).
// Measured (PSNR / masked / SSIM), sphere: perspective 26.67 / 20.51 / 0.9642, parallel
// 28.74 / 22.47 / 0.9782, at a face 25.55 / 25.39 / 0.9741, diagonal 26.40 / 20.24 / 0.9616,
// fov 150 41.49 / 23.10 / 0.9987; engine: perspective 26.44 / 21.54 / 0.9687, parallel
// 27.64 / 22.83 / 0.9751, diagonal 27.51 / 22.33 / 0.9724, fov 150 39.72 / 21.77 / 0.9986.
// Where the eye sees opaque material in every direction (both "inside" views, the engine "at
// a face" just above its top) both images are one uniform colour, measured identical (MSE
// 0); 50 dB there allows a few differing pixels. (A colour that varies with v above the step
// measures 9-14 dB masked instead: the colour is taken at the first slice past the surface,
// anywhere in the one-voxel edge ramp, where the reference finds the surface value.)
TEST(ShearWarpAccuracy, OpaqueTransferFunction) {
  const TransferFunction tf =
      TransferFunction::parse("0:0:0:0:0,0.45:0:0:0:0,0.45:1:0.8:0.6:1,1:1:0.8:0.6:1");
  const struct {
    const char* spec;
    std::vector<Expected> want;
  } cases[] = {{"sphere",
                {{25.0, 19.0, 0.953},
                 {27.0, 20.5, 0.971},
                 {24.0, 23.5, 0.966},
                 {50.0, 50.0, 0.999},
                 {24.5, 18.5, 0.950},
                 {39.5, 21.5, 0.998}}},
               {"engine:128x128x55",
                {{24.5, 20.0, 0.959},
                 {26.0, 21.0, 0.967},
                 {50.0, 50.0, 0.999},
                 {50.0, 50.0, 0.999},
                 {26.0, 20.5, 0.964},
                 {38.0, 20.0, 0.998}}}};
  for (const auto& c : cases) {
    const Volume v = synthetic(c.spec);
    const std::vector<View> views = standardViews(v);
    for (size_t n = 0; n < views.size(); ++n) {
      const test::ShearWarpResult sw = test::renderShearWarp(v, tf, views[n].camera, kSize, kSize);
      int64_t partial = 0, nonFinite = 0, opaque = 0;
      for (const IntermediateImage& image : sw.intermediates) {
        for (int y = 0; y < image.height(); ++y) {
          for (int x = 0; x < image.width(); ++x) {
            const glm::vec4 p = image.rgba(x, y);
            nonFinite += !isFinite(p);
            partial += p.a != 0.0f && p.a != 1.0f;
            opaque += p.a == 1.0f;
          }
        }
      }
      for (const glm::vec4& p : sw.image.pixels()) nonFinite += !isFinite(p);
      EXPECT_EQ(nonFinite, 0) << c.spec << " " << views[n].name;
      EXPECT_EQ(partial, 0) << c.spec << " " << views[n].name;
      EXPECT_GT(opaque, 0) << c.spec << " " << views[n].name;
      expectAccuracy(std::string("opaque ") + c.spec, v, tf, views[n], c.want[n]);
    }
  }
}

// The oracle is the contract itself: a TF with colour everywhere and opacity nowhere draws
// nothing, so every pixel is the background, bit for bit (alpha 0), in every view, in both
// renderers; and no cell survives classification, so shear-warp samples nothing.
TEST(ShearWarpAccuracy, TransparentTransferFunctionGivesTheBackground) {
  const TransferFunction tf = TransferFunction::parse("0:1:0.5:0.2:0,1:0.3:1:1:0");
  const glm::dvec3 background(0.2, 0.4, 0.6);
  const glm::vec4 want(glm::vec3(background), 0.0f);
  for (const char* spec : {"marschner-lobb", "engine:64x64x28"}) {
    const Volume v = synthetic(spec);
    for (const View& view : standardViews(v)) {
      test::ShearWarpSettings settings;
      settings.background = background;
      const test::ShearWarpResult sw = test::renderShearWarp(v, tf, view.camera, 64, 64, settings);
      reference::RayCastOptions options;
      options.background = background;
      const Image ref = test::renderReference(v, tf, view.camera, 64, 64, options);
      EXPECT_EQ(pixelsDiffering(sw.image, want), 0) << spec << " " << view.name;
      EXPECT_EQ(pixelsDiffering(ref, want), 0) << spec << " " << view.name;
      EXPECT_EQ(sw.stats.samples, 0) << spec << " " << view.name;
    }
  }
}

// A float volume with anisotropic voxels: two smooth blobs and a ripple, defined in physical
// coordinates (the same shape whatever the spacing) over [-1, 1] of the longest extent.
Volume anisotropicBlobs(Dims dims, glm::dvec3 spacing) {
  Volume v(SampleType::kFloat32, dims, spacing);
  const glm::dvec3 n(static_cast<double>(dims.x), static_cast<double>(dims.y),
                     static_cast<double>(dims.z));
  const glm::dvec3 extent = n * spacing;
  const double half = std::max({extent.x, extent.y, extent.z}) / 2.0;
  float* out = v.samples<float>();
  for (int64_t k = 0; k < dims.z; ++k) {
    for (int64_t j = 0; j < dims.y; ++j) {
      for (int64_t i = 0; i < dims.x; ++i) {
        const glm::dvec3 index(static_cast<double>(i), static_cast<double>(j),
                               static_cast<double>(k));
        const glm::dvec3 p = (index - (n - 1.0) / 2.0) * spacing / half;
        const glm::dvec3 a = p - glm::dvec3(0.25, -0.1, 0.2);
        const glm::dvec3 b = p - glm::dvec3(-0.35, 0.3, -0.3);
        const double value = std::exp(-glm::dot(a, a) / 0.15) +
                             0.8 * std::exp(-glm::dot(b, b) / 0.06) +
                             0.15 * (1.0 + std::cos(5.0 * p.x + 3.0 * p.y));
        out[v.index(i, j, k)] = static_cast<float>(value);
      }
    }
  }
  v.finalize();
  return v;
}

// Voxels 1:1:4 (40x40x10) and 1:1:10 (40x40x4) of one physical shape. The principal axis is
// voted in physical units, so the view from +z composites the z slices and the view from +x
// the x slices. Two accuracy limits show, both the method's:
// - seen along z, rays sample only at the 10 (or 4) thick slices, 4 (10) times coarser along
//   the ray than the reference's settled step: 46.17 / 43.99 / 0.9927 at 1:1:4 and
//   31.39 / 29.03 / 0.9553 at 1:1:10 (the isotropic 40^3 copy measures 53.2 dB);
// - seen along x, q counts pixels per voxel *index*, so the intermediate image has one
//   pixel per 4 (10) physical units along z, and the warp stretches it: 39.27 / 37.28 /
//   0.9729 at 1:1:4, 27.05 / 24.82 / 0.8665 at 1:1:10 (isotropic 50.5 dB). With q equal to
//   the aspect ratio (one pixel per unit along z) the same views measure 55.98 / 53.86 /
//   0.9986 and 58.24 / 55.57 / 0.9991.
TEST(ShearWarpAccuracy, AnisotropicVoxels) {
  const TransferFunction tf =
      TransferFunction::parse("0:0:0:0:0,0.2:0.1:0.2:0.6:0.01,0.5:0.9:0.6:0.3:0.08,1:1:1:0.9:0.25");
  const View along{"along z", perspectiveAt(2.8 * kDirection)};
  const View side{"along x", perspectiveAt({2.5, 0.6, 1.0})};
  const struct {
    double ratio;
    Expected alongZ, alongX, alongXFine;
  } cases[] = {{4.0, {44.5, 42.0, 0.990}, {37.5, 35.5, 0.964}, {54.0, 52.0, 0.998}},
               {10.0, {29.5, 27.5, 0.941}, {25.5, 23.0, 0.826}, {56.5, 54.0, 0.998}}};
  for (const auto& c : cases) {
    const glm::dvec3 spacing(1.0, 1.0, c.ratio);
    const Volume v = anisotropicBlobs({40, 40, std::lround(40.0 / c.ratio)}, spacing);
    const std::string name = "1:1:" + std::to_string(std::lround(c.ratio));
    EXPECT_EQ(test::planFor(v, along.camera, kSize, kSize).parts.at(0).principalAxis, 2);
    EXPECT_EQ(test::planFor(v, side.camera, kSize, kSize).parts.at(0).principalAxis, 0);
    expectAccuracy(name, v, tf, along, c.alongZ);
    expectAccuracy(name, v, tf, side, c.alongX);
    expectAccuracy(name, v, tf, side, c.alongXFine, kSize, c.ratio);
  }
}

// The contract: a one-sample axis leaves the domain (box of voxel centres) flat, so nothing
// is drawn (docs/rendering-contract.md). Both renderers must give the background bit for
// bit, including for an eye in the plane of the slab and an eye "inside" it, which the
// split must neither throw on nor fill.
TEST(ShearWarpAccuracy, OneSampleAxesDrawNothing) {
  const TransferFunction tf = TransferFunction::ramp();
  const glm::dvec3 background(0.1, 0.2, 0.3);
  const glm::vec4 want(glm::vec3(background), 0.0f);
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = 2.8 * kDirection;
  parallel.orthoHeight = 1.5;
  const View views[] = {{"perspective", perspectiveAt(2.8 * kDirection)},
                        {"parallel", parallel},
                        {"in the plane z = 0", perspectiveAt({0.3, 0.2, 0.0}, 60.0)},
                        {"at the centre", perspectiveAt({0.0, 0.0, 0.0001}, 90.0)}};
  for (const Dims dims :
       {Dims{1, 16, 16}, Dims{16, 1, 16}, Dims{16, 16, 1}, Dims{1, 1, 1}, Dims{1, 1, 9}}) {
    Volume v(SampleType::kUint8, dims, {1, 1, 1});
    std::fill_n(v.samples<uint8_t>(), v.voxelCount(), uint8_t{200});  // opaque-ish if drawn
    v.finalize();
    for (const View& view : views) {
      const std::string what = volume::dimsText(dims) + " " + view.name;
      test::ShearWarpSettings settings;
      settings.background = background;
      test::ShearWarpResult sw;
      try {
        sw = test::renderShearWarp(v, tf, view.camera, 32, 32, settings);
      } catch (const Error& e) {
        ADD_FAILURE() << what << ": " << e.what();
        continue;
      }
      reference::RayCastOptions options;
      options.background = background;
      const Image ref = test::renderReference(v, tf, view.camera, 32, 32, options);
      EXPECT_EQ(pixelsDiffering(sw.image, want), 0) << what;
      EXPECT_EQ(pixelsDiffering(ref, want), 0) << what;
      EXPECT_EQ(sw.stats.samples, 0) << what;
    }
  }
}

// The smallest volume with a domain: one cell, 0.5 world units wide, two slices. At q = 1
// the intermediate image holds the cell's 2x2 corner rays and the warp stretches them over
// the ~64 screen pixels the cell covers (and its edge over as many): measured 17.88 / 17.88
// / 0.3483 (perspective), 18.95 / 18.95 / 0.3545 (parallel), 15.33 / 15.33 / 0.2372
// (parallel straight down z). At q = 64 (about one ray per screen pixel) what is left is
// the method: two samples, half weight each, for the trilinear field through a TF whose
// opacity climbs 0.05 -> 0.6, and in oblique views a band along the side faces where rays
// cross only one slice: 26.35 / 22.25 / 0.8173, 26.01 / 21.79 / 0.8023, and down z, with no
// such band, 33.60 / 27.85 / 0.9630.
TEST(ShearWarpAccuracy, TwoByTwoByTwo) {
  Volume v(SampleType::kUint8, {2, 2, 2}, {1, 1, 1});
  const uint8_t values[8] = {0, 255, 60, 200, 120, 30, 255, 90};
  std::copy(values, values + 8, v.samples<uint8_t>());
  v.finalize();
  const TransferFunction tf =
      TransferFunction::parse("0:0.2:0.3:1:0.05,0.5:1:0.5:0.2:0.3,1:1:1:0.6:0.6");
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = 2.8 * kDirection;
  parallel.orthoHeight = 1.0;
  CameraSpec down = parallel;
  down.eye = {0.0, 0.0, 2.8};
  const struct {
    View view;
    Expected coarse, fine;
  } cases[] = {{{"perspective", perspectiveAt(2.8 * kDirection, 20.0)},
                {16.0, 16.0, 0.152},
                {24.5, 20.5, 0.762}},
               {{"parallel", parallel}, {17.0, 17.0, 0.160}, {24.5, 20.0, 0.742}},
               {{"down z", down}, {13.5, 13.5, 0.008}, {32.0, 26.0, 0.951}}};
  for (const auto& c : cases) {
    expectAccuracy("2x2x2", v, tf, c.view, c.coarse, kSize, 1.0);
    expectAccuracy("2x2x2", v, tf, c.view, c.fine, kSize, 64.0);
  }
}

// Error against q at 160x160, where the engine's 64 voxels span ~107 screen pixels (1.7
// pixels per voxel) and Marschner-Lobb's 41 span ~107 (2.6 per voxel). Measured PSNR:
//   engine:64x64x28   q 0.5 31.51, 1 38.01, 2 39.87, 4 41.03, 8 41.02 dB
//   marschner-lobb    q 0.5 22.83, 1 25.92, 2 32.40, 4 38.34, 8 43.37 dB
// The engine's error falls until intermediate pixels are about screen pixels (q ~ 1.7 on
// the front slice, ~2.3 on the back one) and is flat from q = 4 (what remains is slice
// sampling); Marschner-Lobb's rays keep changing within a screen pixel (its signal sits just
// under the voxel Nyquist limit), so finer rays keep helping the warp's reconstruction.
// Each step must gain at least half of what it measured; flat means within 0.5 dB.
TEST(ShearWarpAccuracy, QualitySweep) {
  const double qualities[5] = {0.5, 1.0, 2.0, 4.0, 8.0};
  const struct {
    const char* spec;
    TransferFunction tf;
    double minGain[3];  // 0.5 -> 1, 1 -> 2, 2 -> 4
    bool flatAt8;
  } cases[] = {{"engine:64x64x28", engineTf(), {3.0, 0.9, 0.5}, true},
               {"marschner-lobb", marschnerLobbTf(), {1.5, 3.0, 3.0}, false}};
  for (const auto& c : cases) {
    const Volume v = synthetic(c.spec);
    double psnr[5];
    for (int n = 0; n < 5; ++n)
      psnr[n] = measure(c.spec, v, c.tf, standardViews(v)[0], 160, qualities[n]).metrics.psnr;
    for (int n = 0; n < 3; ++n)
      EXPECT_GE(psnr[n + 1] - psnr[n], c.minGain[n]) << c.spec << " q " << qualities[n + 1];
    if (c.flatAt8) {
      EXPECT_LT(std::abs(psnr[4] - psnr[3]), 0.5) << c.spec;
    } else {
      EXPECT_GT(psnr[4], psnr[3]) << c.spec;
    }
  }
}

// Early ray termination changes a pixel by at most what its threshold allows
// (docs/rendering-contract.md): a pixel is finished once its alpha reaches tau, and everything
// behind it could add at most its remaining transmittance 1 - alpha <= 1 - tau to any channel. The
// oracle is the same render with termination off; the bound is checked on the intermediate image
// and on the warped image (a convex combination of intermediate pixels, over a black background),
// with 1e-6 for float rounding. The cell runs do not depend on tau, so every sample off is either
// composited or counted as skipped-opaque: samples(tau) + skippedOpaque(tau) = samples(off).
// Measured with this dense TF, engine:128x128x55, perspective: 346938 samples off, 98043 at
// 0.99 (-72%), 73965 at 0.95 (-79%), max change 0.009998 and 0.050000; parallel 420829,
// 118605, 89347, max change 0.009999 and 0.049992. (The bound is nearly reached: the sample
// after the one that crosses tau is nearly opaque.)
TEST(ShearWarpAccuracy, EarlyTermination) {
  const Volume v = synthetic("engine:128x128x55");
  const TransferFunction tf = TransferFunction::parse(
      "0:0:0:0:0,0.2:0:0:0:0,0.5:0.8:0.5:0.3:0.3,0.7:0.9:0.7:0.5:0.5,1:1:1:1:0.8");
  const float thresholds[3] = {test::kNoEarlyTermination, 0.99f, 0.95f};
  for (const View& view : {standardViews(v)[0], standardViews(v)[1]}) {
    test::ShearWarpResult results[3];
    for (int n = 0; n < 3; ++n) {
      test::ShearWarpSettings s;
      s.options.earlyTermination = thresholds[n];
      results[n] = test::renderShearWarp(v, tf, view.camera, kSize, kSize, s);
      ASSERT_EQ(results[n].intermediates.size(), 1u);
    }
    const test::ShearWarpResult& off = results[0];
    EXPECT_EQ(off.stats.skippedOpaque, 0) << view.name;
    for (int n = 1; n < 3; ++n) {
      const test::ShearWarpResult& r = results[n];
      const double allowed = 1.0 - static_cast<double>(thresholds[n]) + 1e-6;
      double maxIntermediate = 0.0, maxScreen = 0.0;
      const auto& a = r.intermediate().samples();
      const auto& b = off.intermediate().samples();
      for (size_t p = 0; p < a.size(); ++p)
        maxIntermediate = std::max(maxIntermediate, static_cast<double>(std::abs(a[p] - b[p])));
      for (size_t p = 0; p < r.image.pixels().size(); ++p)
        for (int c = 0; c < 4; ++c)
          maxScreen = std::max(maxScreen, static_cast<double>(std::abs(r.image.pixels()[p][c] -
                                                                       off.image.pixels()[p][c])));
      std::printf(
          "ShearWarpAccuracy early termination %-11s tau %.2f: samples %lld of %lld "
          "(%.1f%% fewer), skipped opaque %lld, max change %.6f intermediate, %.6f "
          "screen\n",
          view.name, static_cast<double>(thresholds[n]), static_cast<long long>(r.stats.samples),
          static_cast<long long>(off.stats.samples),
          100.0 *
              (1.0 - static_cast<double>(r.stats.samples) / static_cast<double>(off.stats.samples)),
          static_cast<long long>(r.stats.skippedOpaque), maxIntermediate, maxScreen);
      EXPECT_LE(maxIntermediate, allowed) << view.name << " tau " << thresholds[n];
      EXPECT_LE(maxScreen, allowed) << view.name << " tau " << thresholds[n];
      EXPECT_GT(maxIntermediate, 0.0) << view.name << ": termination never fired";
      EXPECT_EQ(r.stats.samples + r.stats.skippedOpaque, off.stats.samples) << view.name;
      EXPECT_EQ(r.stats.skippedByRle, off.stats.skippedByRle) << view.name;
    }
    EXPECT_LT(results[1].stats.samples, off.stats.samples) << view.name;
    EXPECT_LT(results[2].stats.samples, results[1].stats.samples) << view.name;
  }
}

}  // namespace
}  // namespace sw::compositor
