// Non-finite and singular views (docs/shear-warp.md, "The extremes"): a NaN or infinite eye,
// the eye on the centre, a zero up vector or one along the view, a field of view of 0 or
// 180 degrees, a singular or non-finite view matrix as a compositor receives it, and a zero
// voxel spacing. Each must end in one clear sw::Error naming what is wrong, from both
// renderers where both take the input; never a crash (an SW_CHECK abort), a hang, or an image.
// Each call runs in a forked child with an alarm (errorInChild), so a crash or a hang fails
// only its case, and the message is asserted by its text.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "compositor/view_spec.h"
#include "extremes_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

volume::Volume smallSphere() { return volume::makeSynthetic("sphere:16x16x16", {}); }

void renderShearWarp(const CameraSpec& camera) {
  test::renderShearWarp(smallSphere(), volume::TransferFunction::ramp(), camera, 16, 16);
}
void renderReference(const CameraSpec& camera) {
  test::renderReference(smallSphere(), volume::TransferFunction::ramp(), camera, 16, 16);
}

TEST(SingularView, BadCamerasAreOneClearErrorInBothRenderers) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    const char* name;
    std::function<void(CameraSpec&)> spoil;
    const char* message;
  } cases[] = {
      {"NaN eye", [&](CameraSpec& c) { c.eye.y = nan; }, "--eye: the eye position is not finite"},
      {"infinite eye", [&](CameraSpec& c) { c.eye.x = inf; },
       "--eye: the eye position is not finite"},
      {"NaN center", [&](CameraSpec& c) { c.center.z = nan; }, "--center/--up: not finite"},
      {"eye == center", [](CameraSpec& c) { c.center = c.eye; },
       "--center: the center equals the eye"},
      {"zero up", [](CameraSpec& c) { c.up = glm::dvec3(0.0); },
       "--up: the up vector is zero or parallel to the view direction"},
      {"up along the view", [](CameraSpec& c) { c.up = c.center - c.eye; },
       "--up: the up vector is zero or parallel to the view direction"},
      {"fovy 180", [](CameraSpec& c) { c.fovyDeg = 180.0; },
       "--fovy: the field of view must lie strictly between 0 and 180 degrees"},
      {"fovy 0", [](CameraSpec& c) { c.fovyDeg = 0.0; },
       "--fovy: the field of view must lie strictly between 0 and 180 degrees"},
      {"NaN fovy", [&](CameraSpec& c) { c.fovyDeg = nan; },
       "--fovy: the field of view must lie strictly between 0 and 180 degrees"},
  };
  for (const auto& c : cases) {
    CameraSpec camera = test::perspectiveCamera({0.3, 0.2, 2.0});
    c.spoil(camera);
    EXPECT_EQ(test::errorInChild([&] { renderShearWarp(camera); }), c.message)
        << "shear-warp, " << c.name;
    EXPECT_EQ(test::errorInChild([&] { renderReference(camera); }), c.message)
        << "reference, " << c.name;
  }
}

// What a compositor receives over the wire is a matrix, not a camera (view_spec.h), so the
// factorization checks the matrix itself.
TEST(SingularView, SingularOrNonFiniteViewMatricesAreErrors) {
  const volume::Volume volume = smallSphere();
  const compositor::ViewSpec good =
      compositor::viewSpecOf(test::perspectiveCamera({0.3, 0.2, 2.0}), 16, 16);
  const auto plan = [&](const compositor::ViewSpec& view) {
    compositor::planFrame(view, volume.dims(), volume.spacing(), 1.0);
  };
  compositor::ViewSpec zero = good;
  zero.clipFromRelative = glm::dmat4(0.0);
  EXPECT_EQ(test::errorInChild([&] { plan(zero); }),
            "view: the view matrix is singular (no eye point)");
  compositor::ViewSpec nanEntry = good;
  nanEntry.clipFromRelative[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(test::errorInChild([&] { plan(nanEntry); }),
            "view: the view matrix has non-finite entries");
  compositor::ViewSpec nanEye = good;
  nanEye.eyeWorld.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(test::errorInChild([&] { plan(nanEye); }),
            "view: the view matrix has non-finite entries");
  compositor::ViewSpec empty = good;
  empty.width = 0;
  EXPECT_EQ(test::errorInChild([&] { plan(empty); }), "view: the viewport 0x16 is empty");
}

// Readers refuse a zero spacing in a header or flag (format_errors_test.cpp); the renderer's
// entry points take the spacing apart from the volume too, from a session or a caller. This
// case found that planFrame and planView planned a view with a zero or negative spacing
// without complaint (and named the matrix, not the spacing, for a NaN one); they now check
// the spacing first.
TEST(SingularView, ZeroOrNonFiniteSpacingIsAnError) {
  const volume::Volume volume = smallSphere();
  const compositor::ViewSpec view =
      compositor::viewSpecOf(test::perspectiveCamera({0.3, 0.2, 2.0}), 16, 16);
  for (const glm::dvec3 spacing :
       {glm::dvec3(0.0, 1.0, 1.0), glm::dvec3(1.0, 1.0, 0.0), glm::dvec3(0.0),
        glm::dvec3(1.0, -1.0, 1.0), glm::dvec3(1.0, std::numeric_limits<double>::infinity(), 1.0),
        glm::dvec3(std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0)}) {
    EXPECT_EQ(test::errorInChild([&] { compositor::planFrame(view, volume.dims(), spacing, 1.0); }),
              "volume: the voxel spacing must be finite and > 0 on every axis")
        << spacing.x << "," << spacing.y << "," << spacing.z;
  }
}

}  // namespace
}  // namespace sw
