// Analytic oracles for the reference ray caster. A constant medium has transmittance
// exp(-sigma * chord) with sigma = -ln(1 - a) / d0 (docs/rendering-contract.md's opacity
// correction), and the caster cuts each clipped chord into equal segments, so it reproduces that
// value up to floating-point rounding whatever the step: tolerances here are float32 storage
// (~1e-7) with headroom, not discretisation error.

#include "reference/ray_caster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "reference/reference_camera.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"

namespace sw::reference {
namespace {

using volume::Dims;
using volume::SampleType;
using volume::TransferFunction;
using volume::Volume;

// float32 image storage rounds to ~6e-8 relative; 1e-6 leaves room for the double sums.
constexpr double kStorageTolerance = 1e-6;

Volume constantVolume(Dims dims, glm::dvec3 spacing, uint8_t value) {
  Volume v(SampleType::kUint8, dims, spacing);
  std::fill_n(v.samples<uint8_t>(), v.voxelCount(), value);
  v.finalize();
  return v;
}

TransferFunction constantTf(double a) {
  return TransferFunction({{0, 1, 1, 1, a}, {1, 1, 1, 1, a}});
}

// Half extents of the rendered domain (box spanned by voxel centres) in world units.
glm::dvec3 domainHalf(const Volume& v) {
  const glm::dvec3 n(static_cast<double>(v.dims().x), static_cast<double>(v.dims().y),
                     static_cast<double>(v.dims().z));
  return (n - 1.0) * v.spacing() * v.worldScale() / 2.0;
}

double d0Of(const Volume& v) {
  const glm::dvec3 s = v.spacing();
  return std::min({s.x, s.y, s.z}) * v.worldScale();
}

// Length of the part of the ray origin + t dir, t >= tMin, inside the axis-aligned box
// |x| <= half, computed by clipping the parameter interval against each face in turn.
double chordInBox(glm::dvec3 origin, glm::dvec3 dir, double tMin, glm::dvec3 half) {
  double lo = tMin, hi = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    for (double sign : {-1.0, 1.0}) {
      // Inside the face's half-space: sign * (origin + t dir)[a] <= half[a].
      const double rate = sign * dir[a];
      const double slack = half[a] - sign * origin[a];
      if (rate == 0.0) {
        if (slack < 0.0) return 0.0;
      } else if (rate > 0.0) {
        hi = std::min(hi, slack / rate);
      } else {
        lo = std::max(lo, slack / rate);
      }
    }
  }
  return hi > lo ? hi - lo : 0.0;
}

TEST(RayCasterFog, ParallelViewAlongEachAxisMatchesBeerLambert) {
  const Volume fog = constantVolume({24, 17, 9}, {1.0, 1.0, 1.0}, 128);
  const double a = 0.1;
  const double sigma = -std::log(1.0 - a) / d0Of(fog);
  const glm::dvec3 half = domainHalf(fog);
  for (int axis = 0; axis < 3; ++axis) {
    CameraSpec camera;
    camera.projection = Projection::kParallel;
    camera.eye = glm::dvec3(0.0);
    camera.eye[axis] = 2.0;
    camera.up = axis == 1 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    camera.orthoHeight = 1.2;
    RayCastOptions options;
    options.step = 0.37;  // deliberately not dividing the chord: segments are equalised
    const Image image = rayCast(fog, constantTf(a), camera, 48, 48, options);
    const double expected = 1.0 - std::exp(-sigma * 2.0 * half[axis]);
    const ReferenceCamera rays(camera, 48, 48);
    int inside = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 48; ++x) {
        const Ray ray = rays.ray(x, y);
        const double chord = chordInBox(ray.origin, ray.direction, ray.tMin, half);
        const double want = chord > 0.0 ? 1.0 - std::exp(-sigma * chord) : 0.0;
        ASSERT_NEAR(image.at(x, y).a, want, kStorageTolerance)
            << "axis " << axis << " pixel " << x << "," << y;
        // White medium on black: colour equals opacity.
        ASSERT_NEAR(image.at(x, y).r, want, kStorageTolerance);
        if (chord > 0.0) {
          ++inside;
          ASSERT_NEAR(want, expected, 1e-12);
        }
      }
    }
    EXPECT_GT(inside, 100) << "the box must cover part of the view";
  }
}

TEST(RayCasterFog, PerspectiveObliqueAnisotropicMatchesChordPerPixel) {
  // Anisotropic voxels (0.5 : 1 : 3) make d0 the smallest spacing, and an oblique eye makes
  // every pixel's chord different; the analytic chord comes from the test's own clipping.
  const Volume fog = constantVolume({40, 20, 6}, {0.5, 1.0, 3.0}, 200);
  const double a = 0.05;
  const double sigma = -std::log(1.0 - a) / d0Of(fog);
  CameraSpec camera;
  camera.eye = {1.3, 0.9, 2.1};
  camera.center = {0.05, -0.02, 0.0};
  camera.fovyDeg = 35.0;
  const Image image = rayCast(fog, constantTf(a), camera, 64, 48, RayCastOptions{});
  const ReferenceCamera rays(camera, 64, 48);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const Ray ray = rays.ray(x, y);
      const double chord = chordInBox(ray.origin, ray.direction, ray.tMin, domainHalf(fog));
      ASSERT_NEAR(image.at(x, y).a, 1.0 - std::exp(-sigma * chord), kStorageTolerance)
          << x << "," << y;
    }
  }
}

TEST(RayCasterFog, EyeInsideTheVolumeCompositesOnlyWhatLiesAhead) {
  const Volume fog = constantVolume({32, 32, 32}, {1, 1, 1}, 90);
  const double a = 0.08;
  const double sigma = -std::log(1.0 - a) / d0Of(fog);
  CameraSpec camera;
  camera.eye = {0.1, -0.05, 0.2};
  camera.center = {0.3, 0.1, -1.0};
  camera.fovyDeg = 120.0;
  const Image image = rayCast(fog, constantTf(a), camera, 40, 40, RayCastOptions{});
  const ReferenceCamera rays(camera, 40, 40);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      const Ray ray = rays.ray(x, y);
      const double chord = chordInBox(ray.origin, ray.direction, 0.0, domainHalf(fog));
      ASSERT_NEAR(image.at(x, y).a, 1.0 - std::exp(-sigma * chord), kStorageTolerance);
    }
  }
}

TEST(RayCasterFog, NearPlaneCutsTheChord) {
  const Volume fog = constantVolume({16, 16, 16}, {1, 1, 1}, 100);
  const double a = 0.2;
  const double sigma = -std::log(1.0 - a) / d0Of(fog);
  const double half = domainHalf(fog).z;
  for (const Projection projection : {Projection::kParallel, Projection::kPerspective}) {
    CameraSpec camera;
    camera.projection = projection;
    camera.eye = {0, 0, 2};
    camera.orthoHeight = 0.5;
    camera.fovyDeg = 5.0;
    camera.near = 2.0 + 0.25 * half;  // the near plane sits at z = -0.25 half
    const Image image = rayCast(fog, constantTf(a), camera, 16, 16, RayCastOptions{});
    const ReferenceCamera rays(camera, 16, 16);
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        const Ray ray = rays.ray(x, y);
        // Only the part beyond the plane z = -0.25 half remains: depth along -z.
        const double chord = chordInBox(ray.origin, ray.direction, ray.tMin, domainHalf(fog));
        const double dz = -ray.direction.z;
        EXPECT_NEAR(chord * dz, 0.75 * half, 1e-12) << "the test's own chord disagrees";
        ASSERT_NEAR(image.at(x, y).a, 1.0 - std::exp(-sigma * chord), kStorageTolerance);
      }
    }
  }
}

TEST(RayCasterSphere, OpticalDepthThroughTheBall) {
  // The sphere phantom's 50% iso-surface is the exact ball (partial-volume edge over one
  // voxel); a TF that is transparent below v = 0.5 and has constant opacity above sees a
  // medium bounded by the trilinear 0.5 level set, which stays within ~0.1 voxel of the ball
  // for radius 25. So the optical depth along a chord at offset b is sigma * 2 sqrt(r^2 - b^2)
  // with the radius known to +-0.1 voxel; the chord's sensitivity to the radius is
  // 2 r / sqrt(r^2 - b^2), and the tolerance below is that band converted to opacity.
  const Volume ball = volume::makeSynthetic("sphere:64x64x64", volume::LoadOptions{});
  const volume::SphereGeometry g = volume::sphereGeometry(ball.dims());
  const double a = 0.03;
  const TransferFunction tf(
      {{0, 1, 1, 1, 0}, {0.5, 1, 1, 1, 0}, {0.5, 1, 1, 1, a}, {1, 1, 1, 1, a}});
  CameraSpec camera;
  camera.projection = Projection::kParallel;
  camera.eye = {0, 0, 3};
  camera.orthoHeight = 1.0;
  const int size = 101;
  RayCastOptions options;
  options.step = 1.0 / 32.0;  // a step TF: midpoint sampling errs by <= step/2 per crossing
  const Image image = rayCast(ball, tf, camera, size, size, options);
  const double voxel = ball.worldScale();
  const double radius = g.radius * voxel;
  const glm::dvec3 centerWorld = (glm::dvec3(g.centerX, g.centerY, g.centerZ) + 0.5) * voxel - 0.5;
  const double sigma = -std::log(1.0 - a) / voxel;
  const ReferenceCamera rays(camera, size, size);
  int checked = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const Ray ray = rays.ray(x, y);
      const double bx = ray.origin.x - centerWorld.x, by = ray.origin.y - centerWorld.y;
      const double b2 = bx * bx + by * by;
      if (b2 > 0.64 * radius * radius) continue;  // grazing chords are dominated by the edge
      const double chord = 2.0 * std::sqrt(radius * radius - b2);
      const double band = 0.1 * voxel * 2.0 * radius / std::sqrt(radius * radius - b2);
      const double lo = 1.0 - std::exp(-sigma * (chord - band));
      const double hi = 1.0 - std::exp(-sigma * (chord + band));
      ASSERT_GE(image.at(x, y).a, lo - kStorageTolerance) << x << "," << y;
      ASSERT_LE(image.at(x, y).a, hi + kStorageTolerance) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(RayCasterExtremes, TransparentTfGivesExactlyTheBackground) {
  const Volume fog = constantVolume({8, 8, 8}, {1, 1, 1}, 255);
  RayCastOptions options;
  options.background = {0.25, 0.5, 0.75};
  const TransferFunction clear({{0, 1, 0, 0, 0}, {1, 0, 1, 0, 0}});
  const Image image = rayCast(fog, clear, CameraSpec{}, 20, 20, options);
  for (const glm::vec4& p : image.pixels()) {
    EXPECT_EQ(p, glm::vec4(0.25f, 0.5f, 0.75f, 0.0f));
  }
}

TEST(RayCasterExtremes, OpaqueTfGivesFrontFacesWithoutNaN) {
  const Volume fog = constantVolume({8, 8, 8}, {1, 1, 1}, 255);
  const TransferFunction opaque({{0, 0.2, 0.4, 0.6, 1}, {1, 0.2, 0.4, 0.6, 1}});
  CameraSpec camera;
  camera.projection = Projection::kParallel;
  camera.orthoHeight = 0.5;  // inside the box's footprint everywhere
  const Image image = rayCast(fog, opaque, camera, 16, 16, RayCastOptions{});
  for (const glm::vec4& p : image.pixels()) {
    EXPECT_EQ(p, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  }
}

TEST(RayCasterExtremes, NaNVoxelsAreTransparentAndInfinitiesClamp) {
  // float32: v = (x - min) / (max - min) over finite samples; +Inf -> 1, -Inf -> 0. A sample
  // whose trilinear stencil touches a NaN voxel is transparent.
  Volume v(SampleType::kFloat32, {4, 4, 4}, {1, 1, 1});
  float* s = v.samples<float>();
  std::fill_n(s, 64, 2.0f);
  s[0] = 1.0f;
  s[63] = 3.0f;
  s[v.index(1, 1, 1)] = std::numeric_limits<float>::infinity();
  s[v.index(2, 1, 1)] = -std::numeric_limits<float>::infinity();
  s[v.index(1, 2, 2)] = std::numeric_limits<float>::quiet_NaN();
  v.finalize();
  EXPECT_EQ(v.nanCount(), 1);
  EXPECT_EQ(v.infCount(), 2);
  EXPECT_DOUBLE_EQ(v.normalized(0), 0.0);
  EXPECT_DOUBLE_EQ(v.normalized(5), 0.5);
  EXPECT_DOUBLE_EQ(v.normalized(1, 1, 1), 1.0);
  EXPECT_DOUBLE_EQ(v.normalized(2, 1, 1), 0.0);
  EXPECT_TRUE(std::isnan(v.normalized(1, 2, 2)));
  const Image image = rayCast(v, TransferFunction::ramp(), CameraSpec{}, 32, 32, RayCastOptions{});
  for (const glm::vec4& p : image.pixels())
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c]));
}

TEST(RayCasterExtremes, OneVoxelThickVolumeHasAnEmptyDomain) {
  // docs/rendering-contract.md: the domain is the box spanned by voxel centres; with one sample
  // along an axis that box is flat, so no ray has a chord inside it and the image is background.
  const Volume slab = constantVolume({1, 16, 16}, {1, 1, 1}, 255);
  const Image image =
      rayCast(slab, TransferFunction::ramp(), CameraSpec{}, 16, 16, RayCastOptions{});
  for (const glm::vec4& p : image.pixels()) EXPECT_EQ(p.a, 0.0f);
}

TEST(RayCasterThreads, ThreadCountDoesNotChangeAnyBit) {
  const Volume ball = volume::makeSynthetic("sphere:24x24x24", volume::LoadOptions{});
  CameraSpec camera;
  camera.eye = {0.7, 0.4, 1.9};
  RayCastOptions one;
  one.threads = 1;
  RayCastOptions many;
  many.threads = 7;
  const Image a = rayCast(ball, TransferFunction::ramp(), camera, 33, 29, one);
  const Image b = rayCast(ball, TransferFunction::ramp(), camera, 33, 29, many);
  EXPECT_EQ(a.pixels(), b.pixels());
}

TEST(RayCasterErrors, BadArgumentsAreUserErrors) {
  const Volume fog = constantVolume({4, 4, 4}, {1, 1, 1}, 10);
  const TransferFunction tf = TransferFunction::ramp();
  EXPECT_THROW(rayCast(fog, tf, CameraSpec{}, 0, 10, RayCastOptions{}), Error);
  RayCastOptions badStep;
  badStep.step = 1e-9;
  EXPECT_THROW(rayCast(fog, tf, CameraSpec{}, 4, 4, badStep), Error);
  CameraSpec same;
  same.center = same.eye;
  EXPECT_THROW(rayCast(fog, tf, same, 4, 4, RayCastOptions{}), Error);
  CameraSpec nanEye;
  nanEye.eye.x = std::nan("");
  EXPECT_THROW(rayCast(fog, tf, nanEye, 4, 4, RayCastOptions{}), Error);
  CameraSpec wideOpen;
  wideOpen.fovyDeg = 180.0;
  EXPECT_THROW(rayCast(fog, tf, wideOpen, 4, 4, RayCastOptions{}), Error);
}

}  // namespace
}  // namespace sw::reference
