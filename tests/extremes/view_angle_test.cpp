// Fields of view up to 179 degrees and views exactly between principal axes (docs/shear-warp.md,
// "The extremes"). Oracles: the reference ray caster (bounds below the lowest PSNR measured,
// quoted beside them), finiteness, and for the ties determinism: rendering the same tie twice
// gives the same bits, since ties go to the lower axis rather than to rounding noise.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "extremes_support.h"

namespace sw {
namespace {

bool sameBits(const Image& a, const Image& b) {
  return a.pixels().size() == b.pixels().size() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(glm::vec4)) ==
             0;
}

// Near a face the volume spans about 170 degrees, so at 179 degrees the outer pixels look
// almost sideways (tan 89.5 degrees = 115) and the volume fills the middle; inside it fills
// every pixel. Measured (PSNR, dB) at fovy 30 / 90 / 150 / 170 / 179: near a face 44.71 /
// 39.18 / 44.10 / 50.08 / 56.97 (the wider, the more pixels the volume leaves empty), inside
// 46.40 / 48.08 / 36.29 / 35.12 / 36.65 (the outer pixels' rays cross the slices of their
// pyramid at up to 89.5 degrees, where one sample per slice is sparsest along the ray).
TEST(ViewAngle, FieldsOfViewUpTo179Degrees) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const double face = test::faceHalfDepth(volume);
  const struct {
    const char* name;
    glm::dvec3 eye, center;
    double minPsnr;
  } places[] = {{"near a face", {0.1, 0.05, face + 0.05}, {0.0, 0.0, 0.0}, 37.5},
                {"inside", {0.1, 0.05, 0.2}, {0.0, 0.0, -1.0}, 33.5}};
  for (const auto& place : places) {
    for (double fovy : {30.0, 90.0, 150.0, 170.0, 179.0}) {
      CameraSpec camera;
      camera.eye = place.eye;
      camera.center = place.center;
      camera.fovyDeg = fovy;
      const std::string what = std::string(place.name) + ", fovy " + std::to_string(fovy);
      test::expectNearReference(what, volume, tf, camera, 64, 64, place.minPsnr);
    }
  }
}

// Measured (PSNR, dB): perspective x = z and y = z 33.80, x = y = z 30.49, -x = y = -z 31.54
// (split into two or three pyramids along the tied axes); parallel 27.88, 27.88, 27.51,
// 27.26 (one axis, the lower one, for the whole image; Marschner-Lobb's rings seen at 45
// degrees to the slices).
TEST(ViewAngle, ExactDiagonalsAndAxisTiesAreDeterministicAndAccurate) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = test::marschnerLobbTf();
  const double d = 2.8;
  const struct {
    const char* name;
    glm::dvec3 eye;
    int lowerAxis;  // the axis a parallel view must choose
  } ties[] = {{"x = z", {d / std::sqrt(2.0), 0.0, d / std::sqrt(2.0)}, 0},
              {"y = z", {0.0, d / std::sqrt(2.0), d / std::sqrt(2.0)}, 1},
              {"x = y = z", glm::dvec3(d / std::sqrt(3.0)), 0},
              {"-x = y = -z", glm::dvec3(-1.0, 1.0, -1.0) * (d / std::sqrt(3.0)), 0}};
  for (const auto& tie : ties) {
    for (Projection projection : {Projection::kPerspective, Projection::kParallel}) {
      CameraSpec camera;
      camera.projection = projection;
      camera.eye = tie.eye;
      camera.orthoHeight = 1.5;  // what fovy 30 spans at 2.8
      // up (0, 1, 0) is parallel to no tie direction here but y = z, which gets (1, 0, 0).
      if (tie.eye.x == 0.0) camera.up = {1.0, 0.0, 0.0};
      const std::string what = std::string("tie ") + tie.name + ", " + projectionName(projection);
      test::expectNearReference(what, volume, tf, camera, 64, 64,
                                projection == Projection::kParallel ? 26.0 : 29.0);
      if (projection == Projection::kParallel) {
        const compositor::ViewPlan plan = test::planFor(volume, camera, 64, 64);
        ASSERT_EQ(plan.parts.size(), 1u) << what;
        EXPECT_EQ(plan.parts[0].principalAxis, tie.lowerAxis) << what;
      }
      EXPECT_TRUE(sameBits(test::renderShearWarp(volume, tf, camera, 64, 64).image,
                           test::renderShearWarp(volume, tf, camera, 64, 64).image))
          << what;
    }
  }
}

}  // namespace
}  // namespace sw
