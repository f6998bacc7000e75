// The factorization identities of docs/shear-warp.md. The oracle is direct projection with
// the 4x4 matrix: every object point, sheared onto its slice and warped, must land where
// clipFromIndex puts it. All arithmetic is double, so agreement is ~1e-12 relative; 1e-8
// pixels leaves room for matrix inversion and conditioning at wide fields of view.

#include "compositor/view_factorization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/trigonometric.hpp>
#include <random>

#include "compositor/camera_matrices.h"
#include "core/error.h"

namespace sw::compositor {
namespace {

constexpr double kPixelTolerance = 1e-8;

struct Scene {
  volume::Dims dims{64, 48, 40};
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  int width = 320, height = 240;
  double quality = 1.0;
};

ViewInput viewFor(const CameraSpec& camera, const Scene& s,
                  glm::dvec3 volumeCenter = glm::dvec3(0.0)) {
  const CameraMatrices m = cameraMatrices(camera, s.width, s.height);
  return {m.clipFromRelative * relativeFromIndex(s.dims, s.spacing, volumeCenter, m.eyeWorld),
          s.width, s.height, s.quality};
}

glm::dvec2 projectDirect(const ViewInput& view, const glm::dvec3& index) {
  const glm::dvec4 clip = view.clipFromIndex * glm::dvec4(index, 1.0);
  return {(clip.x / clip.w + 1.0) / 2.0 * view.width, (1.0 - clip.y / clip.w) / 2.0 * view.height};
}

glm::dvec2 projectSheared(const Factorization& f, const glm::dvec3& index) {
  const glm::dvec4 p = glm::inverse(f.indexFromPermuted) * glm::dvec4(index, 1.0);
  const glm::dvec2 uv = f.intermediateOf(p.x, p.y, p.z);
  return f.screenOf(uv.x, uv.y);
}

CameraSpec perspective(glm::dvec3 eye, double fovy = 30.0) {
  CameraSpec c;
  c.eye = eye;
  c.fovyDeg = fovy;
  return c;
}

void expectIdentities(const CameraSpec& camera, const Scene& s) {
  const ViewInput view = viewFor(camera, s);
  const Factorization f = factorize(view, s.dims, s.spacing);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const glm::dvec3 x(unit(random) * static_cast<double>(s.dims.x - 1),
                       unit(random) * static_cast<double>(s.dims.y - 1),
                       unit(random) * static_cast<double>(s.dims.z - 1));
    const glm::dvec2 want = projectDirect(view, x);
    const glm::dvec2 got = projectSheared(f, x);
    ASSERT_NEAR(got.x, want.x, kPixelTolerance) << projectionName(camera.projection);
    ASSERT_NEAR(got.y, want.y, kPixelTolerance) << projectionName(camera.projection);
  }
  // The shear sends the eye to infinity along k.
  glm::dmat4 shear(1.0);
  shear[2][0] = f.shearI;
  shear[2][1] = f.shearJ;
  shear[2][3] = f.shearW;
  const glm::dvec4 e = shear * (glm::inverse(f.indexFromPermuted) * f.eyeIndex);
  EXPECT_NEAR(e.x / e.z, 0.0, 1e-12);
  EXPECT_NEAR(e.y / e.z, 0.0, 1e-12);
  EXPECT_NEAR(e.w / e.z, 0.0, 1e-12);
  // Front slice exactly q pixels per voxel; the others no larger.
  EXPECT_DOUBLE_EQ(f.sliceScale(0.0), s.quality);
  for (int64_t k = 0; k < f.nk; ++k) {
    const double a = f.sliceScale(static_cast<double>(k));
    EXPECT_GT(a, 0.0);
    EXPECT_LE(a, s.quality);
    if (!f.perspective) {
      EXPECT_EQ(a, s.quality);
    }
    // Every slice's corners land inside the intermediate image.
    for (int corner = 0; corner < 4; ++corner) {
      const glm::dvec2 uv = f.intermediateOf((corner & 1) ? static_cast<double>(f.ni - 1) : 0.0,
                                             (corner & 2) ? static_cast<double>(f.nj - 1) : 0.0,
                                             static_cast<double>(k));
      EXPECT_GE(uv.x, 0.0);
      EXPECT_GE(uv.y, 0.0);
      EXPECT_LE(uv.x, f.imageWidth);
      EXPECT_LE(uv.y, f.imageHeight);
    }
  }
}

TEST(ViewFactorization, PerspectiveIdentities) {
  const Scene s;
  expectIdentities(perspective({0.3, 0.2, 2.8}), s);
  expectIdentities(perspective({-2.1, 0.4, -0.9}), s);
  expectIdentities(perspective({0.2, -3.0, 0.5}), s);
}

TEST(ViewFactorization, ParallelIdentities) {
  Scene s;
  CameraSpec c;
  c.projection = Projection::kParallel;
  c.orthoHeight = 1.4;
  for (glm::dvec3 eye :
       {glm::dvec3(0.3, 0.2, 2.8), glm::dvec3(-2, 0.5, -1), glm::dvec3(0.1, 3, 0.2)}) {
    c.eye = eye;
    expectIdentities(c, s);
    const Factorization f = factorize(viewFor(c, s), s.dims, s.spacing);
    EXPECT_FALSE(f.perspective);
    EXPECT_EQ(f.shearW, 0.0);
  }
}

TEST(ViewFactorization, OffAxisIdentities) {
  const Scene s;
  CameraSpec c;
  c.projection = Projection::kOffAxis;
  c.eye = {0.25, -0.1, 1.9};
  c.screenLL = {-0.9, -0.6, 0.8};
  c.screenLR = {0.7, -0.6, 0.8};
  c.screenUL = {-0.9, 0.5, 0.8};
  expectIdentities(c, s);
}

TEST(ViewFactorization, AnisotropicAndQuality) {
  Scene s;
  s.dims = {40, 50, 12};
  s.spacing = {0.7, 0.7, 3.5};
  s.quality = 1.7;
  expectIdentities(perspective({0.9, 0.7, 2.2}), s);
  expectIdentities(perspective({2.5, 0.3, 0.4}), s);
}

TEST(ViewFactorization, FieldOfViewChangesOnlyTheWarp) {
  const Scene s;
  const Factorization base =
      factorize(viewFor(perspective({0.5, 0.4, 2.5}, 30.0), s), s.dims, s.spacing);
  for (double fovy : {1.0, 90.0, 150.0, 179.0}) {
    const CameraSpec camera = perspective({0.5, 0.4, 2.5}, fovy);
    const Factorization f = factorize(viewFor(camera, s), s.dims, s.spacing);
    EXPECT_EQ(f.principalAxis, base.principalAxis);
    EXPECT_NEAR(f.shearI, base.shearI, 1e-12) << fovy;
    EXPECT_NEAR(f.shearJ, base.shearJ, 1e-12);
    EXPECT_NEAR(f.shearW, base.shearW, 1e-12);
    EXPECT_EQ(f.imageWidth, base.imageWidth);
    EXPECT_EQ(f.imageHeight, base.imageHeight);
    if (fovy < 170.0) expectIdentities(camera, s);
  }
}

TEST(ViewFactorization, CaveWallsSeenByOneEyeShareTheShear) {
  const Scene s;
  const glm::dvec3 eye(0.1, 0.05, 1.2);
  CameraSpec front;
  front.projection = Projection::kOffAxis;
  front.eye = eye;
  front.screenLL = {-1.5, -1.5, -1.5};
  front.screenLR = {1.5, -1.5, -1.5};
  front.screenUL = {-1.5, 1.5, -1.5};
  CameraSpec left = front;
  left.screenLL = {-1.5, -1.5, 1.5};
  left.screenLR = {-1.5, -1.5, -1.5};
  left.screenUL = {-1.5, 1.5, 1.5};
  CameraSpec floor = front;
  floor.screenLL = {-1.5, -1.5, 1.5};
  floor.screenLR = {1.5, -1.5, 1.5};
  floor.screenUL = {-1.5, -1.5, -1.5};
  const Factorization a = factorize(viewFor(front, s), s.dims, s.spacing);
  for (const CameraSpec& wall : {left, floor}) {
    const Factorization b = factorize(viewFor(wall, s), s.dims, s.spacing);
    EXPECT_EQ(a.principalAxis, b.principalAxis);
    EXPECT_EQ(a.reversed, b.reversed);
    EXPECT_NEAR(a.shearI, b.shearI, 1e-12);
    EXPECT_NEAR(a.shearJ, b.shearJ, 1e-12);
    EXPECT_NEAR(a.shearW, b.shearW, 1e-12);
    EXPECT_NEAR(a.offsetU, b.offsetU, 1e-9);
    EXPECT_EQ(a.imageWidth, b.imageWidth);
  }
}

TEST(ViewFactorization, EyeAtInfinityConvergesToParallel) {
  // A dolly zoom: the eye recedes along one direction while the field of view narrows to
  // keep the volume's size; the shear approaches the parallel one with error ~ L / D.
  const Scene s;
  const glm::dvec3 direction = glm::normalize(glm::dvec3(0.4, 0.3, 1.0));
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = direction * 3.0;
  parallel.orthoHeight = 1.5;
  const Factorization limit = factorize(viewFor(parallel, s), s.dims, s.spacing);
  double previous = INFINITY;
  for (double distance : {1e1, 1e2, 1e3, 1e4}) {
    const double fovy = glm::degrees(2.0 * std::atan(0.75 / distance));
    const Factorization f =
        factorize(viewFor(perspective(direction * distance, fovy), s), s.dims, s.spacing);
    EXPECT_EQ(f.principalAxis, limit.principalAxis);
    const double error = std::abs(f.shearI - limit.shearI) + std::abs(f.shearJ - limit.shearJ);
    EXPECT_LT(error, 3.0 / distance) << distance;  // L / D with L ~ 1 world unit
    EXPECT_LT(error, previous);
    previous = error;
  }
}

TEST(ViewFactorization, FarFromTheWorldOriginLosesNoPrecision) {
  const Scene s;
  const glm::dvec3 offset(1e6, -2e6, 5e5);
  const CameraSpec near = perspective({0.6, 0.3, 2.0});
  CameraSpec far = near;
  far.eye += offset;
  far.center += offset;
  const Factorization a = factorize(viewFor(near, s), s.dims, s.spacing);
  const Factorization b = factorize(viewFor(far, s, offset), s.dims, s.spacing);
  EXPECT_NEAR(a.shearI, b.shearI, 1e-9);
  EXPECT_NEAR(a.shearW, b.shearW, 1e-9);
  for (double u : {0.0, 10.0, 50.0})
    EXPECT_NEAR(glm::length(a.screenOf(u, u) - b.screenOf(u, u)), 0.0, 1e-6);
}

TEST(ViewFactorization, PrincipalAxisComparesPhysicalLengths) {
  // 40x40x10 voxels of 1 x 1 x 4: the box is 40 x 40 x 40. A direction with index-space
  // components (1, 0, 0.3) is physically (1, 0, 1.2): the z axis must win.
  const volume::Dims dims{40, 40, 10};
  EXPECT_EQ(choosePrincipalAxis(glm::dvec4(1.0, 0.0, 0.3, 0.0), dims, {1, 1, 4}), 2);
  EXPECT_EQ(choosePrincipalAxis(glm::dvec4(1.0, 0.0, 0.3, 0.0), dims, {1, 1, 1}), 0);
}

TEST(ViewFactorization, ExactDiagonalIsDeterministicAndFinite) {
  const Scene s{{32, 32, 32}, {1, 1, 1}, 200, 200, 1.0};
  const CameraSpec diagonal = perspective({2.0, 2.0, 2.0});
  const Factorization a = factorize(viewFor(diagonal, s), s.dims, s.spacing);
  const Factorization b = factorize(viewFor(diagonal, s), s.dims, s.spacing);
  EXPECT_EQ(a.principalAxis, b.principalAxis);
  EXPECT_TRUE(std::isfinite(a.shearI) && std::isfinite(a.shearJ) && std::isfinite(a.shearW));
  expectIdentities(diagonal, s);
}

TEST(ViewFactorization, HysteresisKeepsTheAxisThroughTrackerNoise) {
  // Parallel views jittering around the x/z diagonal: without a previous axis the choice
  // follows the larger component; with one, it stays until another leads by 2%.
  const volume::Dims dims{32, 32, 32};
  const glm::dvec3 spacing{1, 1, 1};
  for (double jitter : {-0.005, 0.0, 0.005}) {
    const glm::dvec4 direction(1.0 + jitter, 0.1, 1.0, 0.0);
    EXPECT_EQ(choosePrincipalAxis(direction, dims, spacing, 0, 0.02), 0) << jitter;
    EXPECT_EQ(choosePrincipalAxis(direction, dims, spacing, 2, 0.02), 2) << jitter;
  }
  EXPECT_EQ(choosePrincipalAxis(glm::dvec4(1.05, 0.1, 1.0, 0.0), dims, spacing, 2, 0.02), 0);
  EXPECT_EQ(choosePrincipalAxis(glm::dvec4(1.0, 0.1, 1.0, 0.0), dims, spacing), 0)
      << "an exact tie goes to the lower axis";
}

TEST(ViewFactorization, VeryLargeVolumesUse64BitIndexMath) {
  // No samples are allocated: the factorization needs only the dimensions. 2048^3 has 2^33
  // voxels; 65536 x 65536 x 1 has 2^32 in one slice, whose intermediate image at q = 1 would
  // exceed the 32768-pixel limit, which is a clear error rather than an overflow.
  Scene big{{2048, 2048, 2048}, {1, 1, 1}, 512, 512, 1.0};
  EXPECT_EQ(big.dims.count(), int64_t{1} << 33);
  expectIdentities(perspective({0.4, 0.3, 2.8}), big);
  Scene sheet{{65536, 65536, 1}, {1, 1, 1}, 512, 512, 1.0};
  EXPECT_EQ(sheet.dims.count(), int64_t{1} << 32);
  EXPECT_THROW(factorize(viewFor(perspective({0.1, 0.2, 2.0}), sheet), sheet.dims, sheet.spacing),
               Error);
  sheet.quality = 0.25;
  const Factorization f =
      factorize(viewFor(perspective({0.1, 0.2, 2.0}), sheet), sheet.dims, sheet.spacing);
  EXPECT_LE(f.imageWidth, 16385 + 2);
}

TEST(ViewFactorization, BadInputsAreErrors) {
  const Scene s;
  ViewInput view = viewFor(perspective({0.3, 0.2, 2.8}), s);
  ViewInput bad = view;
  bad.clipFromIndex[1][2] = NAN;
  EXPECT_THROW(factorize(bad, s.dims, s.spacing), Error);
  bad = view;
  bad.width = 0;
  EXPECT_THROW(factorize(bad, s.dims, s.spacing), Error);
  bad = view;
  bad.quality = 0.0;
  EXPECT_THROW(factorize(bad, s.dims, s.spacing), Error);
  bad.quality = -1.0;
  EXPECT_THROW(factorize(bad, s.dims, s.spacing), Error);
  // The eye inside the volume needs the pyramid split, which a single factorization refuses.
  EXPECT_THROW(factorize(viewFor(perspective({0.05, 0.02, 0.1}), s), s.dims, s.spacing), Error);
}

}  // namespace
}  // namespace sw::compositor
