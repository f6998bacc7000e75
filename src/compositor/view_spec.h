#pragma once
// A view as the compositors receive it: what a frame request carries instead of a camera, so
// that sw-render, the MPI compositor and every display pipe plan a frame from the same
// numbers. The matrix is camera-relative (relative = world - eyeWorld, camera_matrices.h), so
// a CAVE's room frame far from the origin loses no precision.
//
// planFrame() turns it into the view plan and the compositing half-space for one volume. It
// is deterministic: every rank of a compositor group plans the same frame bit for bit.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>

#include "compositor/intermediate_image.h"
#include "compositor/view_factorization.h"
#include "core/camera_spec.h"
#include "volume/volume.h"

namespace sw::compositor {

struct ViewSpec {
  glm::dvec3 eyeWorld{0.0};
  glm::dmat4 clipFromRelative{1.0};
  // In the relative frame, n . relative + d >= 0 is what may be composited (the near plane,
  // or the plane through the eye where parallel rays start). Unset: no such limit.
  std::optional<glm::dvec4> halfSpaceRelative;
  int width = 0, height = 0;  // screen pixels
};

// Throws sw::Error for an invalid camera or an empty viewport.
ViewSpec viewSpecOf(const CameraSpec& camera, int width, int height);

struct FramePlan {
  ViewPlan plan;
  std::optional<glm::dvec4> halfSpaceIndex;  // CompositeOptions::halfSpace for this volume
};

// Throws sw::Error for a zero or non-finite spacing, non-finite matrices, an empty viewport or
// q <= 0 (as planView does).
FramePlan planFrame(const ViewSpec& view, const volume::Dims& dims, const glm::dvec3& spacing,
                    double quality);

// The intermediate pixels of part `f` (sized imageWidth x imageHeight) that the warp reads
// for screen pixels inside `screenWindow`: the bounding box of the window's preimage plus the
// bilinear filter's reach, clamped to the image. The whole image when the preimage is not
// bounded (a window corner maps to or behind the eye plane).
PixelWindow intermediateRegionFor(const Factorization& f, const PixelWindow& screenWindow);

}  // namespace sw::compositor
