// Fully transparent and fully opaque transfer functions (docs/shear-warp.md, "The extremes"),
// held to closed-form answers at the suite's extreme views. Transparent: every pixel is the
// background, bit for bit, and shear-warp composites no sample. Opaque with one colour: a
// ray that meets the domain (the box of voxel centres) for any length d > 0 has opacity
// 1 - (1 - 1)^(d / d0) = 1 and the colour of its first sample, the front face's, so the
// pixel is exactly that colour; a ray that misses is exactly the background. The test finds
// which rays meet the box itself (the contract's camera and a slab test, below), and judges
// the pixels whose neighbourhood of +-2 pixels lies wholly inside or wholly outside the
// silhouette; the band between is the warp's and the sampling's to blend.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <string>
#include <vector>

#include "extremes_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

struct NamedView {
  std::string name;
  CameraSpec camera;
  // Near the edge of a 179-degree view one intermediate pixel spans tens of screen pixels and
  // the neighbourhood below crosses the horizon, so no shear-warp pixel there can be judged.
  bool silhouetteOnlyGrazing = false;
};

std::vector<NamedView> extremeViews(const volume::Volume& v) {
  const glm::dvec3 half =
      0.5 *
      (glm::dvec3(static_cast<double>(v.dims().x), static_cast<double>(v.dims().y),
                  static_cast<double>(v.dims().z)) -
       1.0) *
      v.spacing() * v.worldScale();
  const double voxel = v.worldScale();
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = glm::dvec3(2.0);  // the three-way tie
  parallel.orthoHeight = 1.5;
  CameraSpec dolly = test::perspectiveCamera(3e9 * glm::normalize(glm::dvec3(0.3141, 0.2718, 1.0)));
  dolly.fovyDeg = glm::degrees(2.0 * std::atan(0.75 / 3e9));
  return {{"perspective", test::perspectiveCamera({0.9, 0.8, 2.5})},
          {"parallel tie", parallel},
          {"1e-6 voxels from a face",
           test::perspectiveCamera({0.05, 0.03, half.z + 1e-6 * voxel}, {0.05, 0.03, -1.0}, 100.0)},
          {"1e-6 voxels from a corner", test::perspectiveCamera(half + 1e-6 * voxel, {}, 100.0)},
          {"inside on a slice", test::perspectiveCamera({0.0, 0.0, 0.0}, {0.3, -0.2, -1.0}, 90.0)},
          {"fovy 179 near a face", test::perspectiveCamera({0.1, 0.05, half.z + 0.05}, {}, 179.0),
           true},
          {"fovy 179 inside", test::perspectiveCamera({0.1, 0.05, 0.2}, {0.1, 0.05, -1.0}, 179.0)},
          {"dolly at 3e9", dolly}};
}

TEST(TransferFunctionExtremes, TransparentGivesExactlyTheBackgroundEverywhere) {
  const volume::Volume v = test::marschnerLobb();
  const volume::TransferFunction tf = volume::TransferFunction::parse("0:1:0.5:0.2:0,1:0.3:1:1:0");
  const glm::dvec3 background(0.2, 0.4, 0.6);
  const glm::vec4 want(glm::vec3(background), 0.0f);
  for (const NamedView& view : extremeViews(v)) {
    test::ShearWarpSettings settings;
    settings.background = background;
    const test::ShearWarpResult sw = test::renderShearWarp(v, tf, view.camera, 48, 48, settings);
    reference::RayCastOptions options;
    options.background = background;
    EXPECT_EQ(test::pixelsDiffering(sw.image, want), 0) << view.name;
    EXPECT_EQ(
        test::pixelsDiffering(test::renderReference(v, tf, view.camera, 48, 48, options), want), 0)
        << view.name;
    EXPECT_EQ(sw.stats.samples, 0) << view.name;
  }
}

// The ray through continuous screen point (x, y) as the contract defines it (perspective or
// parallel), written here from docs/rendering-contract.md rather than taken from either
// renderer; true when it meets the box |p| <= half (world units) at some t > 0.
bool rayMeetsBox(const CameraSpec& c, int width, int height, double x, double y,
                 const glm::dvec3& half) {
  const glm::dvec3 forward = glm::normalize(c.center - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double ndcX = 2.0 * x / width - 1.0, ndcY = 1.0 - 2.0 * y / height;
  const double aspect = static_cast<double>(width) / height;
  glm::dvec3 origin = c.eye, direction = forward;
  if (c.projection == Projection::kParallel) {
    origin += 0.5 * c.orthoHeight * (ndcX * aspect * right + ndcY * up);
  } else {
    const double t = std::tan(glm::radians(c.fovyDeg) / 2.0);
    direction = forward + t * (ndcX * aspect * right + ndcY * up);
  }
  double tNear = 0.0, tFar = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (direction[a] == 0.0) {
      if (std::abs(origin[a]) > half[a]) return false;
      continue;
    }
    const double t0 = (-half[a] - origin[a]) / direction[a];
    const double t1 = (half[a] - origin[a]) / direction[a];
    tNear = std::max(tNear, std::min(t0, t1));
    tFar = std::min(tFar, std::max(t0, t1));
  }
  return tNear < tFar;
}

// The screen points around pixel (px, py) whose rays decide it: those within 2 screen pixels,
// and for shear-warp also those within 2 intermediate pixels of where its ray meets the
// intermediate image (the warp's bilinear filter reads one pixel each way, the slice sampling
// another); near a 179-degree view's edge one intermediate pixel spans some 20 screen pixels.
std::vector<glm::dvec2> neighbourhood(const compositor::ViewPlan* plan, int width, int height,
                                      int px, int py) {
  const glm::dvec2 centre(px + 0.5, py + 0.5);
  std::vector<glm::dvec2> points;
  for (double dy : {-2.0, 0.0, 2.0})
    for (double dx : {-2.0, 0.0, 2.0}) points.push_back(centre + glm::dvec2(dx, dy));
  const int part = plan ? plan->partForScreen(centre.x, centre.y, width, height) : -1;
  if (part < 0) return points;
  const compositor::Factorization& f = plan->parts[static_cast<size_t>(part)];
  const glm::dvec3 h = glm::inverse(f.screenFromIntermediate) * glm::dvec3(centre, 1.0);
  for (double dv : {-2.0, 0.0, 2.0})
    for (double du : {-2.0, 0.0, 2.0}) {
      const glm::dvec3 s =
          f.screenFromIntermediate * glm::dvec3(h.x / h.z + du, h.y / h.z + dv, 1.0);
      if (!(s.z > 0.0)) return {};  // beyond the horizon: the pixel is left unjudged
      points.push_back(glm::dvec2(s.x, s.y) / s.z);
    }
  return points;
}

// +1: every ray of the neighbourhood meets the box; -1: none does; 0: the band between.
int coverage(const CameraSpec& c, int width, int height, const std::vector<glm::dvec2>& points,
             const glm::dvec3& half) {
  if (points.empty()) return 0;
  size_t hits = 0;
  for (const glm::dvec2& p : points) hits += rayMeetsBox(c, width, height, p.x, p.y, half);
  return hits == points.size() ? 1 : hits == 0 ? -1 : 0;
}

// Measured: every judged pixel is exact (difference 0) in both renderers, over 424 to 2304
// judged pixels a view (shear-warp judges fewer: its neighbourhood is wider); 1e-6 allows
// for a float rounding of the warp's bilinear weights under another compiler.
TEST(TransferFunctionExtremes, OpaqueGivesTheFrontFaceColourOrTheBackground) {
  const volume::Volume v = volume::makeSynthetic("sphere:24x20x16", volume::LoadOptions{});
  const volume::TransferFunction tf =
      volume::TransferFunction::parse("0:0.9:0.6:0.3:1,1:0.9:0.6:0.3:1");
  const glm::dvec3 background(0.1, 0.2, 0.3);
  const glm::vec4 colour(0.9f, 0.6f, 0.3f, 1.0f), empty(glm::vec3(background), 0.0f);
  const glm::dvec3 half = 0.5 * (glm::dvec3(23.0, 19.0, 15.0)) * v.worldScale();
  constexpr int kSize = 48;
  for (const NamedView& view : extremeViews(v)) {
    test::ShearWarpSettings settings;
    settings.background = background;
    reference::RayCastOptions options;
    options.background = background;
    const test::ShearWarpResult sw =
        test::renderShearWarp(v, tf, view.camera, kSize, kSize, settings);
    const Image images[2] = {sw.image,
                             test::renderReference(v, tf, view.camera, kSize, kSize, options)};
    const glm::dvec3 eye = glm::abs(view.camera.eye);
    const bool eyeInside = eye.x < half.x && eye.y < half.y && eye.z < half.z;
    for (int r = 0; r < 2; ++r) {
      const std::string what = view.name + (r == 0 ? ", shear-warp" : ", reference");
      double worst = 0.0;
      int64_t inside = 0, outside = 0;
      for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
          // With the eye inside the box every ray meets it: no silhouette, every pixel judged.
          const int cover =
              eyeInside ? 1
                        : coverage(view.camera, kSize, kSize,
                                   neighbourhood(r == 0 ? &sw.plan : nullptr, kSize, kSize, px, py),
                                   half);
          const glm::vec4 want = cover > 0 ? colour : empty;
          if (cover == 0) continue;
          (cover > 0 ? inside : outside) += 1;
          for (int c = 0; c < 4; ++c)
            worst =
                std::max(worst, std::abs(static_cast<double>(images[r].at(px, py)[c] - want[c])));
        }
      std::printf("%s: %lld inside, %lld outside, largest difference %.3g\n", what.c_str(),
                  static_cast<long long>(inside), static_cast<long long>(outside), worst);
      EXPECT_EQ(test::nonFinitePixels(images[r]), 0) << what;
      EXPECT_LE(worst, 1e-6) << what;
      if (r == 1 || !view.silhouetteOnlyGrazing) {
        EXPECT_GT(inside + outside, 0) << what;
      }
    }
  }
}

}  // namespace
}  // namespace sw
