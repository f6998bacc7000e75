// Camera conventions (docs/rendering-contract.md): a single bright voxel must land on the pixel
// that the camera projects its centre to. The oracle is independent of the ray caster's camera
// code: glm::lookAt + glm::perspective / glm::ortho for the on-axis cameras, and a line-plane
// intersection with the screen rectangle for off-axis. The bright blob (trilinear around one
// voxel, ramp TF) is point-symmetric about the voxel centre, so its alpha-weighted centroid
// sits on the projected centre up to perspective foreshortening across the blob (second
// order: under 0.05 px at these distances) and pixel sampling of the blob; 0.1 px catches
// the classic half-pixel bug (0.5 px) with a wide margin.

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "reference/ray_caster.h"
#include "volume/transfer_function.h"

namespace sw::reference {
namespace {

using volume::Volume;

constexpr double kCentroidTolerancePx = 0.1;

struct Projected {
  double x, y;  // pixel coordinates: pixel (px, py)'s centre is at (px, py)
};

Volume singleVoxel(int64_t i, int64_t j, int64_t k) {
  Volume v(volume::SampleType::kUint8, {32, 32, 32}, {1, 1, 1});
  v.samples<uint8_t>()[v.index(i, j, k)] = 255;
  v.finalize();
  return v;
}

glm::dvec3 voxelCenterWorld(const Volume& v, int64_t i, int64_t j, int64_t k) {
  const double m = 1.0 / v.worldScale();
  const glm::dvec3 e = v.extent();
  return (glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)) +
          0.5) *
             v.spacing() / m -
         e / (2.0 * m);
}

Projected projectWithGlm(const CameraSpec& c, int w, int h, glm::dvec3 p) {
  const glm::dmat4 view = glm::lookAt(c.eye, c.center, c.up);
  const double aspect = static_cast<double>(w) / h;
  glm::dmat4 projection;
  if (c.projection == Projection::kPerspective) {
    projection = glm::perspective(glm::radians(c.fovyDeg), aspect, 0.01, 100.0);
  } else {
    const double hh = c.orthoHeight / 2.0;
    projection = glm::ortho(-hh * aspect, hh * aspect, -hh, hh, -100.0, 100.0);
  }
  const glm::dvec4 clip = projection * view * glm::dvec4(p, 1.0);
  const double ndcX = clip.x / clip.w, ndcY = clip.y / clip.w;
  return {(ndcX + 1.0) / 2.0 * w - 0.5, (1.0 - ndcY) / 2.0 * h - 0.5};
}

Projected projectOntoScreen(const CameraSpec& c, int w, int h, glm::dvec3 p) {
  const glm::dvec3 right = c.screenLR - c.screenLL, up = c.screenUL - c.screenLL;
  const glm::dvec3 normal = glm::cross(right, up);
  const glm::dvec3 dir = p - c.eye;
  const double t = glm::dot(c.screenLL - c.eye, normal) / glm::dot(dir, normal);
  const glm::dvec3 hit = c.eye + t * dir - c.screenLL;
  const double u = glm::dot(hit, right) / glm::dot(right, right);
  const double v = glm::dot(hit, up) / glm::dot(up, up);
  return {u * w - 0.5, (1.0 - v) * h - 0.5};
}

Projected alphaCentroid(const Image& image) {
  double sum = 0, sx = 0, sy = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const double a = image.at(x, y).a;
      sum += a;
      sx += a * x;
      sy += a * y;
    }
  EXPECT_GT(sum, 0.0) << "the voxel is not in view";
  return {sx / sum, sy / sum};
}

void expectLandsOnProjection(const CameraSpec& camera, int w, int h, int64_t i, int64_t j,
                             int64_t k) {
  const Volume v = singleVoxel(i, j, k);
  const glm::dvec3 center = voxelCenterWorld(v, i, j, k);
  const Projected want = camera.projection == Projection::kOffAxis
                             ? projectOntoScreen(camera, w, h, center)
                             : projectWithGlm(camera, w, h, center);
  RayCastOptions options;
  options.step = 1.0 / 16.0;
  const Image image = rayCast(v, volume::TransferFunction::ramp(), camera, w, h, options);
  const Projected got = alphaCentroid(image);
  EXPECT_NEAR(got.x, want.x, kCentroidTolerancePx) << projectionName(camera.projection);
  EXPECT_NEAR(got.y, want.y, kCentroidTolerancePx) << projectionName(camera.projection);
  // The brightest pixel is the one containing the projected centre.
  int bestX = 0, bestY = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (image.at(x, y).a > image.at(bestX, bestY).a) {
        bestX = x;
        bestY = y;
      }
  EXPECT_EQ(bestX, static_cast<int>(std::lround(want.x)));
  EXPECT_EQ(bestY, static_cast<int>(std::lround(want.y)));
}

TEST(CameraConventions, PerspectiveVoxelLandsOnGlmProjection) {
  CameraSpec camera;
  camera.eye = {0.3, 0.2, 1.4};
  camera.center = {0.05, 0.0, 0.0};
  camera.up = {0.1, 1.0, 0.0};
  camera.fovyDeg = 40.0;
  expectLandsOnProjection(camera, 160, 120, 22, 9, 18);
  expectLandsOnProjection(camera, 160, 120, 7, 25, 11);
}

TEST(CameraConventions, ParallelVoxelLandsOnGlmOrthoProjection) {
  CameraSpec camera;
  camera.projection = Projection::kParallel;
  camera.eye = {-0.8, 0.5, 1.7};
  camera.orthoHeight = 1.1;
  expectLandsOnProjection(camera, 120, 160, 21, 10, 13);
  expectLandsOnProjection(camera, 120, 160, 5, 27, 20);
}

TEST(CameraConventions, OffAxisVoxelLandsWhereTheEyeSeesItOnTheScreen) {
  // A screen rectangle not centred on the eye, as a CAVE wall is for a tracked head.
  CameraSpec camera;
  camera.projection = Projection::kOffAxis;
  camera.eye = {0.25, -0.1, 1.5};
  camera.screenLL = {-0.6, -0.45, 0.6};
  camera.screenLR = {0.5, -0.45, 0.6};
  camera.screenUL = {-0.6, 0.4, 0.6};
  expectLandsOnProjection(camera, 176, 136, 23, 11, 15);
  expectLandsOnProjection(camera, 176, 136, 6, 22, 9);
}

}  // namespace
}  // namespace sw::reference
