// 3D modified Shepp-Logan head phantom. Sources: Shepp & Logan 1974 (the head section);
// Toft 1996, pp. 199-200 (the modified intensities); Schabel's phantom3d 2005 (the 3D
// ellipsoid set). See shepp_logan.h.
#include "volume/shepp_logan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/mat3x3.hpp>
#include <numbers>

namespace sw::volume {
namespace {

// Columns: intensity; semi-axes a, b, c; centre x0, y0, z0; Euler angles phi, theta, psi.
// The original phantom differs only in the intensities (2, -0.98, -0.02, -0.02, 0.01 x 6);
// the modified ones make the inner structures visible at 8 bits.
const std::array<Ellipsoid, 10> kModifiedSheppLogan = {{
    {1.0, {0.6900, 0.920, 0.810}, {0.00, 0.0000, 0.00}, 0.0, 0.0, 0.0},      // skull outside
    {-0.8, {0.6624, 0.874, 0.780}, {0.00, -0.0184, 0.00}, 0.0, 0.0, 0.0},    // brain
    {-0.2, {0.1100, 0.310, 0.220}, {0.22, 0.0000, 0.00}, -18.0, 0.0, 10.0},  // right ventricle
    {-0.2, {0.1600, 0.410, 0.280}, {-0.22, 0.0000, 0.00}, 18.0, 0.0, 10.0},  // left ventricle
    {0.1, {0.2100, 0.250, 0.410}, {0.00, 0.3500, -0.15}, 0.0, 0.0, 0.0},
    {0.1, {0.0460, 0.046, 0.050}, {0.00, 0.1000, 0.25}, 0.0, 0.0, 0.0},
    {0.1, {0.0460, 0.046, 0.050}, {0.00, -0.1000, 0.25}, 0.0, 0.0, 0.0},
    {0.1, {0.0460, 0.023, 0.050}, {-0.08, -0.6050, 0.00}, 0.0, 0.0, 0.0},
    {0.1, {0.0230, 0.023, 0.020}, {0.00, -0.6060, 0.00}, 0.0, 0.0, 0.0},
    {0.1, {0.0230, 0.046, 0.020}, {0.06, -0.6050, 0.00}, 0.0, 0.0, 0.0},
}};

// An ellipsoid prepared for inside tests: ellipsoidFromWorld = R^T, and 1/semi-axis^2.
struct PreparedEllipsoid {
  double intensity;
  glm::dvec3 centre;
  glm::dmat3 ellipsoidFromWorld;
  glm::dvec3 inverseSquaredAxes;
};

glm::dmat3 rotationZ(double angleDeg) {
  const double a = angleDeg * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  // glm is column-major: each inner triple is a column.
  return glm::dmat3(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
}

glm::dmat3 rotationX(double angleDeg) {
  const double a = angleDeg * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c);
}

const std::array<PreparedEllipsoid, 10>& preparedEllipsoids() {
  static const std::array<PreparedEllipsoid, 10> prepared = [] {
    std::array<PreparedEllipsoid, 10> out{};
    for (size_t e = 0; e < kModifiedSheppLogan.size(); ++e) {
      const Ellipsoid& in = kModifiedSheppLogan[e];
      const glm::dmat3 worldFromEllipsoid =
          rotationZ(in.phiDeg) * rotationX(in.thetaDeg) * rotationZ(in.psiDeg);
      out[e] = {in.intensity, in.centre, glm::transpose(worldFromEllipsoid),
                1.0 / (in.semiAxes * in.semiAxes)};
    }
    return out;
  }();
  return prepared;
}

// Voxel centre i of n on [-1, 1]: voxel 0 at -1 and voxel n-1 at +1 (a single voxel sits at
// the centre), so the rendered domain of the contract (first to last voxel centre) is the cube.
double cubeCoordinate(int64_t i, int64_t n) {
  if (n == 1) return 0.0;
  return -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1);
}

}  // namespace

std::span<const Ellipsoid> modifiedSheppLoganEllipsoids() { return kModifiedSheppLogan; }

double sheppLoganDensity(const glm::dvec3& point) {
  double density = 0.0;
  for (const PreparedEllipsoid& e : preparedEllipsoids()) {
    const glm::dvec3 local = e.ellipsoidFromWorld * (point - e.centre);
    const glm::dvec3 squared = local * local * e.inverseSquaredAxes;
    if (squared.x + squared.y + squared.z <= 1.0) density += e.intensity;
  }
  return density;
}

void fillSheppLogan(Volume& volume) {
  const Dims& n = volume.dims();
  uint8_t* out = volume.samples<uint8_t>();
  for (int64_t k = 0; k < n.z; ++k) {
    const double z = cubeCoordinate(k, n.z);
    for (int64_t j = 0; j < n.y; ++j) {
      const double y = cubeCoordinate(j, n.y);
      uint8_t* row = out + volume.index(0, j, k);
      for (int64_t i = 0; i < n.x; ++i) {
        const double density =
            std::clamp(sheppLoganDensity({cubeCoordinate(i, n.x), y, z}), 0.0, 1.0);
        row[i] = static_cast<uint8_t>(std::lround(255.0 * density));
      }
    }
  }
}

}  // namespace sw::volume
