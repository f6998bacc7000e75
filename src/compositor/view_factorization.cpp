#include "compositor/view_factorization.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>
#include <string>

#include "core/check.h"
#include "core/error.h"

namespace sw::compositor {

namespace {

// An eye whose index coordinates exceed this many voxels is at infinity (parallel projection):
// beyond it 1 + sW k differs from 1 by less than double precision resolves across the volume.
constexpr double kParallelDistance = 1e12;

bool finiteMatrix(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

double det3(const std::array<std::array<double, 3>, 3>& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

glm::dvec3 dimsVector(const volume::Dims& d) {
  return {static_cast<double>(d.x), static_cast<double>(d.y), static_cast<double>(d.z)};
}

}  // namespace

glm::dmat4 relativeFromIndex(const volume::Dims& dims, const glm::dvec3& spacing,
                             const glm::dvec3& volumeCenterWorld, const glm::dvec3& eyeWorld) {
  const glm::dvec3 extent = dimsVector(dims) * spacing;
  const double m = std::max({extent.x, extent.y, extent.z});
  const glm::dvec3 scale = spacing / m;
  // world = (index + 0.5) s / m - E / (2m) + centre; subtract the eye before adding so the
  // translation is a small number whenever the eye is near the volume.
  const glm::dvec3 translation =
      (0.5 * spacing - extent / 2.0) / m + (volumeCenterWorld - eyeWorld);
  glm::dmat4 result(1.0);
  for (int a = 0; a < 3; ++a) {
    result[a][a] = scale[a];
    result[3][a] = translation[a];
  }
  return result;
}

glm::dvec4 eyeFromMatrix(const glm::dmat4& clipFromIndex) {
  const int rows[3] = {0, 1, 3};
  glm::dvec4 e;
  for (int skip = 0; skip < 4; ++skip) {
    std::array<std::array<double, 3>, 3> minor{};
    for (int r = 0; r < 3; ++r) {
      int column = 0;
      for (int c = 0; c < 4; ++c) {
        if (c == skip) continue;
        minor[r][column++] = clipFromIndex[c][rows[r]];
      }
    }
    e[skip] = ((skip % 2) ? -1.0 : 1.0) * det3(minor);
  }
  const double length = glm::length(glm::dvec3(e));
  if (!(length > 0.0) && e.w == 0.0) fail("view", "the view matrix is singular (no eye point)");
  const double extentScale = std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)});
  if (std::abs(e.w) * kParallelDistance > extentScale) return e / e.w;
  // Parallel: orient the direction away from the viewer, where clip depth grows.
  glm::dvec3 direction = glm::dvec3(e) / length;
  const double depthRate = clipFromIndex[0][2] * direction.x + clipFromIndex[1][2] * direction.y +
                           clipFromIndex[2][2] * direction.z;
  if (depthRate < 0.0) direction = -direction;
  return glm::dvec4(direction, 0.0);
}

int choosePrincipalAxis(const glm::dvec4& eyeIndex, const volume::Dims& dims,
                        const glm::dvec3& spacing, int previousAxis, double hysteresis) {
  if (eyeIndex.w == 0.0) {
    const glm::dvec3 physical = glm::abs(glm::dvec3(eyeIndex) * spacing);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (physical[a] > physical[axis]) axis = a;
    if (previousAxis >= 0 && previousAxis < 3 && physical[previousAxis] > 0.0 &&
        physical[previousAxis] * (1.0 + hysteresis) >= physical[axis])
      return previousAxis;
    return axis;
  }
  const glm::dvec3 eye(eyeIndex);
  const glm::dvec3 upper = dimsVector(dims) - 1.0;
  int votes[3] = {0, 0, 0};
  double weight[3] = {0.0, 0.0, 0.0};
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c((corner & 1) ? upper.x : 0.0, (corner & 2) ? upper.y : 0.0,
                       (corner & 4) ? upper.z : 0.0);
    const glm::dvec3 physical = glm::abs((c - eye) * spacing);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (physical[a] > physical[axis]) axis = a;
    ++votes[axis];
    for (int a = 0; a < 3; ++a) weight[a] += physical[a];
  }
  int best = 0;
  for (int a = 1; a < 3; ++a)
    if (votes[a] > votes[best] || (votes[a] == votes[best] && weight[a] > weight[best])) best = a;
  return best;
}

glm::dvec2 Factorization::screenOf(double u, double v) const {
  const glm::dvec3 p = screenFromIntermediate * glm::dvec3(u, v, 1.0);
  return {p.x / p.z, p.y / p.z};
}

namespace {

void checkView(const ViewInput& view, const volume::Dims& dims, const glm::dvec3& spacing) {
  // First: a zero or non-finite spacing also spoils the matrix built from it, and the
  // spacing is the cause to name. Unchecked, a zero spacing planned a view without error.
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(spacing[a]) && spacing[a] > 0.0))
      fail("volume", "the voxel spacing must be finite and > 0 on every axis");
  if (!finiteMatrix(view.clipFromIndex)) fail("view", "the view matrix has non-finite entries");
  if (view.width < 1 || view.height < 1)
    fail("view", "the viewport " + std::to_string(view.width) + "x" + std::to_string(view.height) +
                     " is empty");
  if (!(std::isfinite(view.quality) && view.quality > 0.0))
    fail("--quality", "the quality (pixels per voxel) must be finite and > 0");
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) fail("volume", "the volume is empty");
}

// The slices one factorization composites: along `axis`, starting at original slice `base`
// and stepping away from the eye (downwards when reversed), `count` of them.
struct SliceRange {
  int axis;
  bool reversed;
  int64_t base;
  int64_t count;
};

// Margin, in intermediate pixels, composited around a pyramid's own rays so that the warp's
// bilinear filter finds valid neighbours at the seams between pyramids.
constexpr double kPyramidMargin = 2.0;

// The permuted frame of a slice range: axes i, j, k and indexFromPermuted, (i, j, k, 1) ->
// (x, y, z, 1) with x_c = base +- k.
void setPermutedFrame(Factorization& f, const volume::Dims& dims, const SliceRange& range) {
  const int c = range.axis;
  const int ai = (c + 1) % 3, aj = (c + 2) % 3;
  f.principalAxis = c;
  f.reversed = range.reversed;
  f.sliceBase = range.base;
  f.ni = dims[ai];
  f.nj = dims[aj];
  f.nk = range.count;
  glm::dmat4 indexFromPermuted(0.0);
  indexFromPermuted[0][ai] = 1.0;
  indexFromPermuted[1][aj] = 1.0;
  indexFromPermuted[2][c] = range.reversed ? -1.0 : 1.0;
  indexFromPermuted[3][c] = static_cast<double>(range.base);
  indexFromPermuted[3][3] = 1.0;
  f.indexFromPermuted = indexFromPermuted;
}

// The eye in permuted homogeneous coordinates, then the shear that sends it to infinity
// along k: Ms * e = (0, 0, e_k, 0); the quality and the lead-in that follow from the eye.
void setShear(Factorization& f, const ViewInput& view, const volume::Dims& dims,
              const SliceRange& range) {
  const glm::dvec4 e = glm::inverse(f.indexFromPermuted) * f.eyeIndex;
  f.shearI = -e.x / e.z;
  f.shearJ = -e.y / e.z;
  f.shearW = -e.w / e.z;
  f.quality = view.quality;
  if (!f.perspective) return;
  SW_CHECK(e.z < 0.0);  // every slice of the range lies in front of the eye
  const double front = -e.z;
  const double far = front + static_cast<double>(range.count - 1);
  // q pixels per voxel on the front slice; for an eye close to that slice (inside or at
  // a face) that would starve every farther slice, so q holds instead at a reference
  // distance of at least half the range's depth, which caps the front's magnification.
  const double reference = std::max(front, 0.5 * far);
  f.quality = view.quality * reference / front;
  const int c = range.axis;
  const bool startsAtDomainFace = range.reversed ? range.base == dims[c] - 1 : range.base == 0;
  f.leadIn = startsAtDomainFace ? 0.0 : std::min(front, 1.0);
}

// The footprint of the sheared slices in intermediate pixels, [uMin, uMax] x [vMin, vMax]:
// u(k) is monotone in k for fixed (i, j), so the 8 corners bound every slice.
struct Footprint {
  double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
};

Footprint footprintOf(const Factorization& f) {
  const double kUpper = static_cast<double>(f.nk - 1);
  Footprint r;
  for (int corner = 0; corner < 8; ++corner) {
    const double i = (corner & 1) ? static_cast<double>(f.ni - 1) : 0.0;
    const double j = (corner & 2) ? static_cast<double>(f.nj - 1) : 0.0;
    const double k = (corner & 4) ? kUpper : 0.0;
    const double a = f.sliceScale(k);
    r.uMin = std::min(r.uMin, a * (i + f.shearI * k));
    r.uMax = std::max(r.uMax, a * (i + f.shearI * k));
    r.vMin = std::min(r.vMin, a * (j + f.shearJ * k));
    r.vMax = std::max(r.vMax, a * (j + f.shearJ * k));
  }
  return r;
}

// A pyramid's footprint cut to its own rays: per-slice steps with |di si| <= sk and
// |dj sj| <= sk. The step is affine in u: di = (u - tU) sW / q - sI, so the rays form a
// rectangle. False when nothing of the footprint is left.
bool clipToPyramid(const Factorization& f, const glm::dvec3& spacing, Footprint& r) {
  const int c = f.principalAxis;
  const double si = spacing[(c + 1) % 3], sj = spacing[(c + 2) % 3], sk = spacing[c];
  const double scale = f.quality / f.shearW;
  r.uMin = std::max(r.uMin, scale * (f.shearI - sk / si) - kPyramidMargin);
  r.uMax = std::min(r.uMax, scale * (f.shearI + sk / si) + kPyramidMargin);
  r.vMin = std::max(r.vMin, scale * (f.shearJ - sk / sj) - kPyramidMargin);
  r.vMax = std::min(r.vMax, scale * (f.shearJ + sk / sj) + kPyramidMargin);
  return r.uMax > r.uMin && r.vMax > r.vMin;
}

// The intermediate image around the footprint, with half a pixel of margin on each side so
// that every footprint pixel centre lies inside.
void setImage(Factorization& f, const Footprint& r) {
  f.offsetU = 0.5 - r.uMin;
  f.offsetV = 0.5 - r.vMin;
  const double kMaxSide = 1 << 15;
  if (!(r.uMax - r.uMin + 1.0 < kMaxSide && r.vMax - r.vMin + 1.0 < kMaxSide))
    fail("view", "the intermediate image would exceed 32768 pixels per side; lower --quality");
  f.imageWidth = static_cast<int>(std::ceil(r.uMax - r.uMin + 1.0));
  f.imageHeight = static_cast<int>(std::ceil(r.vMax - r.vMin + 1.0));
}

// The warp: clip = clipFromIndex * indexFromPermuted * G^-1 * (u w, v w, k, w), with
// G = image(q, t) * shear. Column k of the product vanishes in rows x, y, w.
void setWarp(Factorization& f, const ViewInput& view) {
  glm::dmat4 shear(1.0);
  shear[2][0] = f.shearI;
  shear[2][1] = f.shearJ;
  shear[2][3] = f.shearW;
  glm::dmat4 image(1.0);
  image[0][0] = image[1][1] = f.quality;
  image[3][0] = f.offsetU;
  image[3][1] = f.offsetV;
  const glm::dmat4 clipFromIntermediate4 =
      view.clipFromIndex * f.indexFromPermuted * glm::inverse(image * shear);
  const int keep[3] = {0, 1, 3};
  glm::dmat3 clipFromIntermediate;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      clipFromIntermediate[col][row] = clipFromIntermediate4[keep[col]][keep[row]];
  // NDC to continuous screen pixels: x from 0 (left) to W, y from 0 (top) to H.
  glm::dmat3 screenFromClip(0.0);
  screenFromClip[0][0] = view.width / 2.0;
  screenFromClip[2][0] = view.width / 2.0;
  screenFromClip[1][1] = -view.height / 2.0;
  screenFromClip[2][1] = view.height / 2.0;
  screenFromClip[2][2] = 1.0;
  f.screenFromIntermediate = screenFromClip * clipFromIntermediate;
}

Factorization build(const ViewInput& view, const volume::Dims& dims, const glm::dvec3& spacing,
                    const glm::dvec4& eyeIndex, const SliceRange& range, bool pyramid) {
  Factorization f;
  f.eyeIndex = eyeIndex;
  f.perspective = eyeIndex.w != 0.0;
  f.pyramid = pyramid;
  setPermutedFrame(f, dims, range);
  setShear(f, view, dims, range);
  Footprint footprint = footprintOf(f);
  if (pyramid && !clipToPyramid(f, spacing, footprint)) {
    f.imageWidth = f.imageHeight = 0;
    return f;
  }
  setImage(f, footprint);
  setWarp(f, view);
  return f;
}

// The dominant axis of a direction in physical units, ties to the lower axis, and its sign:
// the pyramid a ray belongs to. Returns axis * 2 + (negative ? 1 : 0).
int pyramidOf(const glm::dvec3& directionIndex, const glm::dvec3& spacing) {
  const glm::dvec3 physical = glm::abs(directionIndex * spacing);
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (physical[a] > physical[axis]) axis = a;
  return axis * 2 + (directionIndex[axis] < 0.0 ? 1 : 0);
}

// How close to the eye, in voxels, a slice counts as passing through it. A pyramid whose
// front slice lies a distance delta in front of the eye shears by e_i / delta, so placing
// its slices costs double about q n^2 2^-52 / delta intermediate pixels of cancellation
// (n the largest dimension; the eye index itself is only known to rounding). Below this
// tolerance that would exceed 1e-3 pixels, so the slice is left out as one exactly through
// the eye is, and the next slice's lead-in covers the stretch from the eye
// (docs/shear-warp.md, "The pyramid split"). It is 3.7e-10 voxels for 41^3 at q = 1, 9e-7
// for 2048^3, so an eye 1e-6 voxels from a slice keeps that slice.
double eyeOnSliceTolerance(const volume::Dims& dims, double quality) {
  const double n = static_cast<double>(std::max({dims.x, dims.y, dims.z}));
  return quality * n * n * 0x1p-52 / 1e-3;
}

// The slices of axis c strictly in front of the eye (index eyeK) on one side, front first;
// a slice within `onSlice` voxels of the eye belongs to neither side.
SliceRange sliceRangeInFront(int c, bool negative, double eyeK, int64_t n, double onSlice) {
  SliceRange range{c, negative, 0, 0};
  if (!negative) {
    range.base = std::max<int64_t>(0, static_cast<int64_t>(std::floor(eyeK + onSlice)) + 1);
    range.count = n - range.base;
  } else {
    range.base = std::min<int64_t>(n - 1, static_cast<int64_t>(std::ceil(eyeK - onSlice)) - 1);
    range.count = range.base + 1;
  }
  return range;
}

}  // namespace

Factorization factorize(const ViewInput& view, const volume::Dims& dims,
                        const glm::dvec3& spacing) {
  checkView(view, dims, spacing);
  const glm::dvec4 eye = eyeFromMatrix(view.clipFromIndex);
  const int c = choosePrincipalAxis(eye, dims, spacing, view.previousAxis, view.axisHysteresis);
  const int64_t n = dims[c];
  bool reversed;
  if (eye.w != 0.0) {
    const double eyeK = eye[c];
    if (eyeK >= 0.0 && eyeK <= static_cast<double>(n - 1))
      fail("view",
           "the eye lies between slices along the principal axis (inside or beside "
           "the volume); this view needs the pyramid split (planView)");
    reversed = eyeK > static_cast<double>(n - 1);
  } else {
    reversed = eye[c] < 0.0;  // looking towards -x_c: the front is the last slice
  }
  return build(view, dims, spacing, eye, {c, reversed, reversed ? n - 1 : 0, n}, false);
}

ViewPlan planView(const ViewInput& view, const volume::Dims& dims, const glm::dvec3& spacing) {
  checkView(view, dims, spacing);
  ViewPlan plan;
  plan.spacing = spacing;
  plan.eyeIndex = eyeFromMatrix(view.clipFromIndex);
  plan.indexFromClip = glm::inverse(view.clipFromIndex);
  plan.partOfPyramid.fill(-1);
  const glm::dvec4& eye = plan.eyeIndex;
  if (eye.w == 0.0) {
    plan.parts.push_back(factorize(view, dims, spacing));
    return plan;
  }
  // One axis serves every ray when all 8 domain corners lie in one pyramid of the eye
  // (the pyramids are convex cones, so then the whole domain does) and no slice lies
  // behind the eye.
  const glm::dvec3 upper(static_cast<double>(dims.x - 1), static_cast<double>(dims.y - 1),
                         static_cast<double>(dims.z - 1));
  int first = -1;
  bool single = true;
  for (int corner = 0; corner < 8 && single; ++corner) {
    const glm::dvec3 p((corner & 1) ? upper.x : 0.0, (corner & 2) ? upper.y : 0.0,
                       (corner & 4) ? upper.z : 0.0);
    const int pyramid = pyramidOf(p - glm::dvec3(eye), spacing);
    if (first < 0) first = pyramid;
    single = pyramid == first;
  }
  if (single) {
    const int c = first / 2;
    const double eyeK = eye[c];
    if (!(eyeK >= 0.0 && eyeK <= upper[c])) {
      const bool reversed = eyeK > upper[c];
      plan.parts.push_back(build(view, dims, spacing, eye,
                                 {c, reversed, reversed ? dims[c] - 1 : 0, dims[c]}, false));
      plan.partOfPyramid[static_cast<size_t>(first)] = 0;
      plan.single = true;
      return plan;
    }
  }
  // The exact answer (docs/shear-warp.md): the pyramids with apex at the eye, each with its
  // own axis and only the slices in front of the eye; every ray lies in exactly one.
  const double onSlice = eyeOnSliceTolerance(dims, view.quality);
  for (int c = 0; c < 3; ++c) {
    for (int negative = 0; negative < 2; ++negative) {
      const SliceRange range = sliceRangeInFront(c, negative == 1, eye[c], dims[c], onSlice);
      if (range.count <= 0) continue;
      Factorization f = build(view, dims, spacing, eye, range, true);
      if (f.imageWidth <= 0 || f.imageHeight <= 0) continue;
      plan.partOfPyramid[static_cast<size_t>(c * 2 + negative)] =
          static_cast<int>(plan.parts.size());
      plan.parts.push_back(f);
    }
  }
  return plan;
}

int ViewPlan::partForScreen(double px, double py, int width, int height) const {
  if (single || parts.size() == 1) return parts.empty() ? -1 : 0;
  // The screen pixel's ray: unproject one point of it and take the direction from the eye.
  const glm::dvec4 point =
      indexFromClip * glm::dvec4(2.0 * px / width - 1.0, 1.0 - 2.0 * py / height, 0.5, 1.0);
  const glm::dvec3 direction = glm::dvec3(point) / point.w - glm::dvec3(eyeIndex);
  return partOfPyramid[static_cast<size_t>(pyramidOf(direction, spacing))];
}

}  // namespace sw::compositor
