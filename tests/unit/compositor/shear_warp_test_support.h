#pragma once
// Helpers for the shear-warp renderer tests: render one view the way sw-render's
// renderShearWarp does (camera -> cameraMatrices -> relativeFromIndex -> ViewInput ->
// planView -> ShearWarpRenderer::prepare per part -> compositeRows with the camera's
// compositeHalfSpace -> warpPlanToScreen), single-threaded, in one compositeRows call per
// part unless the caller asks for row blocks; and the same view with the reference ray
// caster. The volume is centred at the world origin (docs/rendering-contract.md) unless
// the settings move it (the extremes suite renders scenes far from the origin).

#include <algorithm>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "compositor/camera_matrices.h"
#include "compositor/intermediate_image.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "core/camera_spec.h"
#include "core/check.h"
#include "core/image.h"
#include "reference/ray_caster.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::test {

// Disables early ray termination: a pixel is finished once its alpha reaches the threshold,
// and alpha never exceeds 1 (plus float rounding), so 2 is never reached.
inline constexpr float kNoEarlyTermination = 2.0f;

struct ShearWarpSettings {
  double quality = 1.0;
  // halfSpace is filled from the camera (compositeHalfSpace), as sw-render does.
  compositor::CompositeOptions options;
  glm::dvec3 background{0.0, 0.0, 0.0};
  int rowsPerCall = 0;                     // 0: one compositeRows call over every row of a part
  glm::dvec3 volumeCenter{0.0, 0.0, 0.0};  // world units; the reference has only the origin
};

struct ShearWarpResult {
  compositor::ViewPlan plan;
  std::vector<compositor::IntermediateImage> intermediates;  // one per plan part
  compositor::CompositeStats stats;                          // summed over the parts
  compositor::CompositeOptions options;                      // as composited
  Image image;  // the warped screen image, over the background

  // The single factorization and its intermediate image (views that need no split).
  const compositor::Factorization& factorization() const {
    SW_CHECK_EQ(plan.parts.size(), size_t{1});
    return plan.parts[0];
  }
  const compositor::IntermediateImage& intermediate() const {
    SW_CHECK_EQ(intermediates.size(), size_t{1});
    return intermediates[0];
  }
};

// A perspective camera at `eye` looking at `center`, core/camera_spec.h's defaults otherwise.
inline CameraSpec perspectiveCamera(glm::dvec3 eye, glm::dvec3 center = glm::dvec3(0.0),
                                    double fovyDeg = 30.0) {
  CameraSpec c;
  c.eye = eye;
  c.center = center;
  c.fovyDeg = fovyDeg;
  return c;
}

struct ViewSetup {
  compositor::ViewInput view;
  glm::dmat4 relativeFromIndex;
};

inline ViewSetup viewSetupFor(const volume::Volume& volume, const CameraSpec& camera, int width,
                              int height, double quality,
                              const glm::dvec3& volumeCenter = glm::dvec3(0.0)) {
  const compositor::CameraMatrices m = compositor::cameraMatrices(camera, width, height);
  const glm::dmat4 relativeFromIndex =
      compositor::relativeFromIndex(volume.dims(), volume.spacing(), volumeCenter, m.eyeWorld);
  return {{m.clipFromRelative * relativeFromIndex, width, height, quality}, relativeFromIndex};
}

inline compositor::ViewPlan planFor(const volume::Volume& volume, const CameraSpec& camera,
                                    int width, int height, double quality = 1.0,
                                    const glm::dvec3& volumeCenter = glm::dvec3(0.0)) {
  return compositor::planView(
      viewSetupFor(volume, camera, width, height, quality, volumeCenter).view, volume.dims(),
      volume.spacing());
}

// The single-axis factorization; throws sw::Error where factorize() does (an eye between the
// slices of its principal axis needs planView's pyramid split).
inline compositor::Factorization factorizeView(const volume::Volume& volume,
                                               const CameraSpec& camera, int width, int height,
                                               double quality = 1.0) {
  return compositor::factorize(viewSetupFor(volume, camera, width, height, quality).view,
                               volume.dims(), volume.spacing());
}

inline compositor::CompositeOptions optionsFor(const volume::Volume& volume,
                                               const CameraSpec& camera, int width, int height,
                                               compositor::CompositeOptions options,
                                               const glm::dvec3& volumeCenter = glm::dvec3(0.0)) {
  options.halfSpace = compositor::compositeHalfSpace(
      camera, viewSetupFor(volume, camera, width, height, 1.0, volumeCenter).relativeFromIndex);
  return options;
}

// Composites every intermediate row of f with a renderer (prepare() is called here) into a
// fresh image, in blocks of rowsPerCall rows (0: one call).
inline compositor::IntermediateImage compositeAll(compositor::ShearWarpRenderer& renderer,
                                                  const compositor::Factorization& f,
                                                  const compositor::CompositeOptions& options,
                                                  int rowsPerCall = 0,
                                                  compositor::CompositeStats* stats = nullptr) {
  renderer.prepare(f, options);
  compositor::IntermediateImage image(f.imageWidth, f.imageHeight,
                                      renderer.intermediateLayout(options));
  image.setTint(renderer.intermediateTint(options));
  const int block = rowsPerCall > 0 ? rowsPerCall : std::max(1, f.imageHeight);
  for (int first = 0; first < f.imageHeight; first += block)
    renderer.compositeRows(f, options, image, first, std::min(first + block, f.imageHeight), stats);
  return image;
}

inline ShearWarpResult renderShearWarp(const volume::Volume& volume,
                                       const volume::TransferFunction& tf, const CameraSpec& camera,
                                       int width, int height,
                                       const ShearWarpSettings& settings = {}) {
  ShearWarpResult result;
  result.plan = planFor(volume, camera, width, height, settings.quality, settings.volumeCenter);
  result.options =
      optionsFor(volume, camera, width, height, settings.options, settings.volumeCenter);
  compositor::ShearWarpRenderer renderer(volume, tf);
  for (const compositor::Factorization& f : result.plan.parts)
    result.intermediates.push_back(
        compositeAll(renderer, f, result.options, settings.rowsPerCall, &result.stats));
  result.image = compositor::warpPlanToScreen(result.plan, result.intermediates, width, height,
                                              settings.background);
  return result;
}

inline Image renderReference(const volume::Volume& volume, const volume::TransferFunction& tf,
                             const CameraSpec& camera, int width, int height,
                             const reference::RayCastOptions& options = {},
                             reference::RayCastStats* stats = nullptr) {
  return reference::rayCast(volume, tf, camera, width, height, options, stats);
}

}  // namespace sw::test
