// Volumes of extreme shape (docs/shear-warp.md, "The extremes"): voxels up to 100 times
// longer (or shorter) along one axis, and volumes one or two voxels thick along each axis.
// Oracles: the reference ray caster (bounds below the measured PSNR, quoted beside them),
// finiteness, and for one-voxel-thick volumes the contract itself: the domain (the box of
// voxel centres) is flat, so both renderers draw exactly the background, bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <string>

#include "extremes_support.h"

namespace sw {
namespace {

using volume::Dims;
using volume::SampleType;
using volume::Volume;

glm::dvec3 dimsOf(const Dims& d) {
  return {static_cast<double>(d.x), static_cast<double>(d.y), static_cast<double>(d.z)};
}

// A smooth ball of Gaussian density and a gentle gradient, defined in physical coordinates
// scaled to [-1, 1] over the longest extent, so it has one shape whatever the spacing.
Volume physicalBall(Dims dims, glm::dvec3 spacing) {
  Volume v(SampleType::kFloat32, dims, spacing);
  const glm::dvec3 n = dimsOf(dims);
  const glm::dvec3 extent = n * spacing;
  const double half = std::max({extent.x, extent.y, extent.z}) / 2.0;
  float* out = v.samples<float>();
  for (int64_t k = 0; k < dims.z; ++k)
    for (int64_t j = 0; j < dims.y; ++j)
      for (int64_t i = 0; i < dims.x; ++i) {
        const glm::dvec3 index(static_cast<double>(i), static_cast<double>(j),
                               static_cast<double>(k));
        const glm::dvec3 p = (index - (n - 1.0) / 2.0) * spacing / half;
        const glm::dvec3 d = p - glm::dvec3(0.1, -0.05, 0.05);
        out[v.index(i, j, k)] =
            static_cast<float>(std::exp(-glm::dot(d, d) / 0.3) + 0.2 * (p.x + 1.0));
      }
  v.finalize();
  return v;
}

volume::TransferFunction softTf() {
  return volume::TransferFunction::parse(
      "0:0:0:0:0,0.2:0.1:0.2:0.6:0.01,0.5:0.9:0.6:0.3:0.05,1:1:1:0.9:0.2");
}

// Thick voxels: 64x64x2 of 1 x 1 x 100 (the domain 63 x 63 x 100, two slices along z), and
// thin ones: 32x32x64 of 1 x 1 x 0.01 (a slab 31 x 31 x 0.63, 64 slices), seen along z, along x
// and in parallel along x, at q = 1 and at q = the aspect ratio's worth (100 for the thick
// voxels, 10 for the thin slab). Measured PSNR (dB):
//   1:1:100   along z 27.87 (27.86 at q = 100, not rendered here: a 6400^2 image for no
//             gain; two samples per ray over 100 units of depth are the slice sampling that
//             issue 11 item 2's intermediate slices address);
//             along x 15.79 and parallel 16.40 at q = 1, 53.45 and 54.13 at q = 100 (q counts
//             pixels per voxel index, so at q = 1 each thick slice gets one intermediate row
//             and the warp stretches it into bands)
//   1:1:0.01  along z 30.21 (39.48 at q = 10), along x 37.65 (42.08), parallel 40.08 (43.20)
// Bounds 1.5 to 2 dB below each.
TEST(VolumeShape, SpacingUpToOneToAHundred) {
  const struct {
    const char* name;
    Dims dims;
    glm::dvec3 spacing;
    double fineQuality;
    double minPsnr[3];      // along z, along x, parallel along x at q = 1
    double minFinePsnr[3];  // the same at fineQuality; 0: not rendered (no gain to measure)
  } cases[] = {
      {"1:1:100", {64, 64, 2}, {1.0, 1.0, 100.0}, 100.0, {26.0, 14.0, 14.5}, {0.0, 51.5, 52.0}},
      {"1:1:0.01", {32, 32, 64}, {1.0, 1.0, 0.01}, 10.0, {28.5, 36.0, 38.5}, {37.5, 40.5, 41.5}}};
  CameraSpec parallelSide;
  parallelSide.projection = Projection::kParallel;
  parallelSide.eye = {2.8, 0.3, 0.4};
  parallelSide.orthoHeight = 1.5;
  const CameraSpec views[3] = {test::perspectiveCamera({0.4, 0.3, 2.7}),
                               test::perspectiveCamera({2.7, 0.3, 0.6}), parallelSide};
  for (const auto& c : cases) {
    const Volume v = physicalBall(c.dims, c.spacing);
    for (int n = 0; n < 3; ++n) {
      const std::string what = std::string(c.name) + " view " + std::to_string(n);
      test::expectNearReference(what, v, softTf(), views[n], 64, 64, c.minPsnr[n]);
      if (c.minFinePsnr[n] == 0.0) continue;
      test::ShearWarpSettings fine;
      fine.quality = c.fineQuality;
      test::expectNearReference(what + " fine", v, softTf(), views[n], 64, 64, c.minFinePsnr[n],
                                fine);
    }
  }
}

// Views that stress a flat domain: parallel rays exactly in its plane and exactly along its
// normal, the eye in the plane, and the eye 1e-6 voxels off it.
std::vector<CameraSpec> flatViews(int thinAxis, double voxel) {
  glm::dvec3 normal(0.0), inPlane(0.0);
  normal[thinAxis] = 1.0;
  inPlane[(thinAxis + 1) % 3] = 1.0;
  const glm::dvec3 up = thinAxis == 1 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  std::vector<CameraSpec> views;
  for (const glm::dvec3& along : {normal, inPlane}) {
    CameraSpec c;
    c.projection = Projection::kParallel;
    c.eye = 2.8 * along;
    c.up = glm::length(glm::cross(up, along)) > 0.0 ? up : glm::dvec3(0, 0, 1);
    views.push_back(c);
  }
  CameraSpec inThePlane =
      test::perspectiveCamera(2.0 * inPlane + 0.1 * glm::cross(normal, inPlane));
  inThePlane.up = glm::length(glm::cross(up, inPlane)) > 0.0 ? up : glm::dvec3(0, 0, 1);
  views.push_back(inThePlane);
  CameraSpec justOff = test::perspectiveCamera(1e-6 * voxel * normal + 0.05 * inPlane,
                                               -normal + 0.05 * inPlane, 120.0);
  justOff.up = inPlane;
  views.push_back(justOff);
  return views;
}

TEST(VolumeShape, OneVoxelThickAlongEachAxisDrawsExactlyTheBackground) {
  const glm::dvec3 background(0.1, 0.2, 0.3);
  const glm::vec4 want(glm::vec3(background), 0.0f);
  for (int axis = 0; axis < 3; ++axis) {
    Dims dims{24, 20, 16};
    (axis == 0 ? dims.x : axis == 1 ? dims.y : dims.z) = 1;
    Volume v(SampleType::kUint8, dims, {1, 1, 1});
    std::fill_n(v.samples<uint8_t>(), v.voxelCount(), uint8_t{220});  // opaque if drawn
    v.finalize();
    const std::vector<CameraSpec> views = flatViews(axis, v.worldScale());
    for (size_t n = 0; n < views.size(); ++n) {
      const std::string what = volume::dimsText(dims) + " view " + std::to_string(n);
      test::ShearWarpSettings settings;
      settings.background = background;
      reference::RayCastOptions options;
      options.background = background;
      const test::ShearWarpResult sw =
          test::renderShearWarp(v, volume::TransferFunction::ramp(), views[n], 24, 24, settings);
      const Image ref =
          test::renderReference(v, volume::TransferFunction::ramp(), views[n], 24, 24, options);
      EXPECT_EQ(test::pixelsDiffering(sw.image, want), 0) << what;
      EXPECT_EQ(test::pixelsDiffering(ref, want), 0) << what;
      EXPECT_EQ(sw.stats.samples, 0) << what;
    }
  }
}

// Two voxels thick, the thinnest volume with a domain: one cell along that axis. Measured
// PSNR (dB) over the views of flatViews, for the thin axis x / y / z:
//   along the normal 62.27 / 52.48 / 54.79
//   edge-on          24.06 / 23.38 / 23.49, and 67.17 / 72.34 / 74.29 at q = 16
//   eye in the plane 24.38 / 21.75 / 21.70, and 68.19 / 68.62 / 72.52 at q = 16
//   eye inside, 1e-6 voxels off the mid-plane, 120 degrees: 27.24 / 24.81 / 24.59, the same
//     at q = 4 and 16: most rays leave through the slab's faces within a slice or two, and
//     shear-warp weighs each sample it takes by a whole slice (the side faces' band, as in
//     ShearWarpAccuracy.TwoByTwoByTwo), which no resolution removes
// At q = 1 the slab is a line one intermediate pixel thick that the warp widens; bounds 1.5
// to 2 dB below each.
TEST(VolumeShape, TwoVoxelsThickAlongEachAxisMatchesTheReference) {
  const double minPsnr[4] = {50.0, 21.5, 20.0, 23.0};
  const double minFinePsnr[4] = {50.0, 65.0, 66.5, 22.5};
  for (int axis = 0; axis < 3; ++axis) {
    Dims dims{24, 20, 16};
    (axis == 0 ? dims.x : axis == 1 ? dims.y : dims.z) = 2;
    const Volume v = physicalBall(dims, {1, 1, 1});
    const std::vector<CameraSpec> views = flatViews(axis, v.worldScale());
    for (size_t n = 0; n < views.size(); ++n) {
      const std::string what = volume::dimsText(dims) + " view " + std::to_string(n);
      test::expectNearReference(what, v, softTf(), views[n], 48, 48, minPsnr[n]);
      test::ShearWarpSettings fine;
      fine.quality = 16.0;
      test::expectNearReference(what + " q 16", v, softTf(), views[n], 48, 48, minFinePsnr[n],
                                fine);
    }
  }
}

}  // namespace
}  // namespace sw
