#include "compositor/view_spec.h"

#include <algorithm>
#include <cmath>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "compositor/camera_matrices.h"

namespace sw::compositor {

ViewSpec viewSpecOf(const CameraSpec& camera, int width, int height) {
  const CameraMatrices m = cameraMatrices(camera, width, height);
  return {m.eyeWorld, m.clipFromRelative, compositeHalfSpace(camera, glm::dmat4(1.0)), width,
          height};
}

FramePlan planFrame(const ViewSpec& view, const volume::Dims& dims, const glm::dvec3& spacing,
                    double quality) {
  const glm::dmat4 relative = relativeFromIndex(dims, spacing, glm::dvec3(0.0), view.eyeWorld);
  FramePlan result;
  result.plan =
      planView({view.clipFromRelative * relative, view.width, view.height, quality}, dims, spacing);
  // A plane n . R + d >= 0 with R = relative * X is (transpose(relative) * (n, d)) . X >= 0.
  if (view.halfSpaceRelative)
    result.halfSpaceIndex = glm::transpose(relative) * *view.halfSpaceRelative;
  return result;
}

PixelWindow intermediateRegionFor(const Factorization& f, const PixelWindow& screenWindow) {
  const PixelWindow whole{0, 0, f.imageWidth, f.imageHeight};
  if (screenWindow.empty()) return {0, 0, 0, 0};
  const glm::dmat3 intermediateFromScreen = glm::inverse(f.screenFromIntermediate);
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  for (int corner = 0; corner < 4; ++corner) {
    const double x = (corner & 1) ? screenWindow.x1 : screenWindow.x0;
    const double y = (corner & 2) ? screenWindow.y1 : screenWindow.y0;
    const glm::dvec3 h = intermediateFromScreen * glm::dvec3(x, y, 1.0);
    // The screen and intermediate planes are both in front of the eye, so a window corner
    // with a non-positive w lies beyond the horizon of the intermediate plane.
    if (!(h.z > 0.0) || !std::isfinite(h.x / h.z) || !std::isfinite(h.y / h.z)) return whole;
    u0 = std::min(u0, h.x / h.z);
    u1 = std::max(u1, h.x / h.z);
    v0 = std::min(v0, h.y / h.z);
    v1 = std::max(v1, h.y / h.z);
  }
  // The warp samples pixel centres bilinearly: a point u reads pixels floor(u - 0.5) and the
  // next one; one more pixel on each side absorbs rounding of the inverse.
  const auto clampTo = [](double value, int limit) {
    return static_cast<int>(std::clamp(value, 0.0, static_cast<double>(limit)));
  };
  PixelWindow region{clampTo(std::floor(u0 - 0.5) - 1.0, f.imageWidth),
                     clampTo(std::floor(v0 - 0.5) - 1.0, f.imageHeight),
                     clampTo(std::floor(u1 - 0.5) + 3.0, f.imageWidth),
                     clampTo(std::floor(v1 - 0.5) + 3.0, f.imageHeight)};
  if (region.empty()) return {0, 0, 0, 0};
  return region;
}

}  // namespace sw::compositor
