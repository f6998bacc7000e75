#pragma once
// Factorization of a view into a 3D shear with per-slice scale and a 2D projective warp
// (Lacroute & Levoy 1994; the perspective form of Schulze, Niemeier & Lang 2001, used by
// Schulze & Lang's parallel renderer; see docs/shear-warp.md). Everything here is double.
//
// Frames:
//   index     voxel (x, y, z) of the volume, centred at integer coordinates.
//   permuted  (i, j, k) = (x_{c+1}, x_{c+2}, x_c) for principal axis c, with k reversed when
//             needed so that slice k = 0 is the front slice (nearest the eye) and k grows
//             away from it.
//   intermediate  the sheared image: slice k's voxel (i, j) lands at
//             u = a_k (i + sI k) + tU,  v = a_k (j + sJ k) + tV,  a_k = q / (1 + sW k),
//             continuous coordinates, pixel (x, y) covering [x, x+1) x [y, y+1).
//   screen    output pixels, continuous, pixel (px, py) centred at (px + 0.5, py + 0.5),
//             row 0 at the top (docs/rendering-contract.md).
// In the sheared frame every viewing ray runs along k: a ray is one intermediate pixel, and
// the warp screenFromIntermediate maps it to the screen.

#include <array>
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "volume/volume.h"

namespace sw::compositor {

struct ViewInput {
  glm::dmat4 clipFromIndex;  // compose camera-relative (see relativeFromIndex)
  int width = 0;             // screen pixels
  int height = 0;
  double quality = 1.0;  // q: intermediate pixels per voxel on the front slice
  // Axis hysteresis for a single principal axis (parallel projection): the previous frame's
  // axis is kept until another axis leads it by this fraction, so tracker noise around a
  // 45-degree view cannot make the axis flicker. -1: no previous frame.
  int previousAxis = -1;
  double axisHysteresis = 0.02;
};

struct Factorization {
  bool perspective = true;
  // Eye in index space, homogeneous: a point (w = 1) in perspective, the viewing direction
  // (w = 0, pointing away from the viewer) in parallel projection.
  glm::dvec4 eyeIndex{0.0};
  int principalAxis = 2;           // c: 0 = x, 1 = y, 2 = z
  bool reversed = false;           // slices step towards -x_c
  int64_t sliceBase = 0;           // original x_c of slice k = 0: x_c = sliceBase +- k
  int64_t ni = 0, nj = 0, nk = 0;  // nk: slices of this factorization, front to back
  bool pyramid = false;            // one of the pyramids of a split view
  // Slice units of domain in front of slice 0 that slice 0 stands for: 0 when the domain
  // starts at slice 0, the eye's distance (at most 1) when the eye is inside the domain.
  double leadIn = 0.0;
  double shearI = 0.0, shearJ = 0.0, shearW = 0.0;  // sI, sJ, sW
  // Pixels per voxel on slice 0: the view's q, raised for a pyramid whose front slice is
  // close to the eye (the magnification cap, see planView), so that far slices keep
  // resolution. Reported as front_pixels_per_voxel.
  double quality = 1.0;
  double offsetU = 0.0, offsetV = 0.0;  // tU, tV
  int imageWidth = 0, imageHeight = 0;  // intermediate image, in pixels
  glm::dmat4 indexFromPermuted{1.0};
  glm::dmat3 screenFromIntermediate{1.0};  // homogeneous (u, v, 1) -> screen pixel

  double sliceScale(double k) const { return quality / (1.0 + shearW * k); }
  // Intermediate position of permuted point (i, j) on slice k.
  glm::dvec2 intermediateOf(double i, double j, double k) const {
    const double a = sliceScale(k);
    return {a * (i + shearI * k) + offsetU, a * (j + shearJ * k) + offsetV};
  }
  // Permuted (i, j) on slice k seen by intermediate position (u, v): the inverse of the above.
  glm::dvec2 sliceOf(double u, double v, double k) const {
    const double w = 1.0 + shearW * k;
    return {(u - offsetU) * w / quality - shearI * k, (v - offsetV) * w / quality - shearJ * k};
  }
  // Change of permuted (i, j) per slice along the ray through (u, v); the ray's step between
  // slices is (di, dj, 1) in permuted index units.
  glm::dvec2 rayStepPerSlice(double u, double v) const {
    return {(u - offsetU) * shearW / quality - shearI, (v - offsetV) * shearW / quality - shearJ};
  }
  glm::dvec2 screenOf(double u, double v) const;
};

// relative = world - eyeWorld for the contract's placement of `volume` (centred at
// volumeCenterWorld, longest edge 1), composed so that no large number appears when the eye
// and the volume are both far from the world origin.
glm::dmat4 relativeFromIndex(const volume::Dims& dims, const glm::dvec3& spacing,
                             const glm::dvec3& volumeCenterWorld, const glm::dvec3& eyeWorld);

// The eye as the right null vector of rows {0, 1, 3} of clipFromIndex (no inverse needed;
// robust to a degenerate depth row), normalised: w = 1 for a point, or w = 0 and a unit
// direction pointing away from the viewer.
glm::dvec4 eyeFromMatrix(const glm::dmat4& clipFromIndex);

// Single principal axis factorization. The axis is the vote of the 8 domain corners (in
// physical units, so anisotropic voxels count right), ties going to the lower axis; the eye
// must lie outside the slab of slices along that axis (no slice on both sides of the eye).
// Throws sw::Error for a zero or non-finite spacing, non-finite matrices, an empty viewport,
// q <= 0, or an eye inside the slab (that case needs the pyramid split).
Factorization factorize(const ViewInput& view, const volume::Dims& dims, const glm::dvec3& spacing);

// A view as the set of factorizations that together cover every ray: one when a single
// principal axis serves the whole volume (parallel projection, or all 8 domain corners in one
// pyramid of the eye with no slice behind it), otherwise one per pyramid with apex at the
// eye (docs/shear-warp.md): the eye close to a face or inside the volume. Every screen ray
// belongs to exactly one part; neighbouring parts overlap by a margin of intermediate pixels
// so the warp can filter across the seams.
struct ViewPlan {
  std::vector<Factorization> parts;
  bool single = false;
  glm::dvec4 eyeIndex{0.0};
  glm::dmat4 indexFromClip{1.0};
  glm::dvec3 spacing{1.0};
  std::array<int, 6> partOfPyramid{};  // pyramid (axis * 2 + negative) -> part, -1 if none
  // The part whose rays include screen point (px, py) (continuous pixels), -1 for none.
  int partForScreen(double px, double py, int width, int height) const;
};

ViewPlan planView(const ViewInput& view, const volume::Dims& dims, const glm::dvec3& spacing);

// Principal axis alone, as factorize() chooses it (exposed for tests and hysteresis).
int choosePrincipalAxis(const glm::dvec4& eyeIndex, const volume::Dims& dims,
                        const glm::dvec3& spacing, int previousAxis = -1, double hysteresis = 0.0);

}  // namespace sw::compositor
