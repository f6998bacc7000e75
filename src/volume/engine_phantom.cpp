// The "engine" phantom: a constructive-solid-geometry machine part built from analytic signed
// distance functions (boxes with rounded edges, capped cylinders; union = min, subtraction =
// max(a, -b)), sampled with a one-voxel partial-volume ramp. It stands in for the GE engine
// block CT used by Lacroute & Levoy 1994 and Schulze & Lang's parallel perspective
// shear-warp; the geometry is this project's own. See engine_phantom.h.
#include "volume/engine_phantom.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <numbers>
#include <vector>

namespace sw::volume {
namespace {

using glm::dvec3;

// Half the default volume's size: the part spans [-128, 128] x [-128, 128] x [-55, 55]
// engine units, whatever the sample counts.
constexpr double kHalfX = 128.0;
constexpr double kHalfY = 128.0;
constexpr double kHalfZ = 55.0;

// The two long bores run along x through the block; their axes (y, z):
constexpr double kMainAxisY = 28.0, kMainAxisZ = 4.0;
constexpr double kLowerAxisY = -34.0, kLowerAxisZ = -26.0;

// Signed distances in engine units, positive outside the material.
struct Distances {
  double cast;
  double steel;
};

double square(double x) { return x * x; }

// Axis-aligned box of half extents `half` whose edges and corners are rounded with `radius`.
double roundedBox(const dvec3& p, const dvec3& centre, const dvec3& half, double radius) {
  const dvec3 q = glm::abs(p - centre) - (half - radius);
  const dvec3 outside = glm::max(q, dvec3(0.0));
  return std::sqrt(glm::dot(outside, outside)) + std::min(std::max({q.x, q.y, q.z}), 0.0) - radius;
}

// Capped cylinder from how far the point lies outside its radius and outside its length
// (either negative inside).
double cappedCylinder(double radialExcess, double axialExcess) {
  const double r = std::max(radialExcess, 0.0);
  const double a = std::max(axialExcess, 0.0);
  return std::sqrt(r * r + a * a) + std::min(std::max(radialExcess, axialExcess), 0.0);
}

// Centre of the nearest of `count` equal features at first, first + pitch, ...: for a row of
// identical convex features, symmetric about their centres, the nearest one is the one with
// the nearest centre, so a row costs one distance evaluation instead of `count`.
double nearestInRow(double x, double first, double pitch, int count) {
  const double k = std::clamp(std::round((x - first) / pitch), 0.0, static_cast<double>(count - 1));
  return first + k * pitch;
}

Distances engineDistances(dvec3 p) {
  // Every feature is mirror-symmetric in x, so it is written for x >= 0 only. Folding here
  // also makes the sampled volume exactly symmetric, rounding included.
  p.x = std::abs(p.x);

  const double block = roundedBox(p, {0.0, 0.0, -3.0}, {108.0, 84.0, 41.0}, 12.0);
  const double flange = roundedBox(p, {0.0, 0.0, -46.0}, {122.0, 100.0, 6.0}, 4.0);
  // Five cooling ribs across the top (x = 0, +-44, +-88), between the cylinder bores.
  const double rib =
      roundedBox(p, {nearestInRow(p.x, 0.0, 44.0, 3), 0.0, 42.0}, {3.0, 70.0, 6.0}, 2.0);
  const double mainRadial = std::sqrt(square(p.y - kMainAxisY) + square(p.z - kMainAxisZ));
  const double lowerRadial = std::sqrt(square(p.y - kLowerAxisY) + square(p.z - kLowerAxisZ));
  // Bearing bosses on both end faces around the main bore (x from 100 to 120).
  const double boss = cappedCylinder(mainRadial - 30.0, std::abs(p.x - 110.0) - 10.0);
  const double solid = std::min({block, flange, rib, boss});

  // The long bores go through everything: infinite cylinders.
  const double mainBore = mainRadial - 21.0;
  const double lowerBore = lowerRadial - 11.0;
  // Four blind cylinder bores (x = +-22, +-66) from above the top down to z = -8, which
  // leaves 7 units of metal over the lower bore.
  const double cylinderX = nearestInRow(p.x, 22.0, 44.0, 2);
  const double cylinderBore = cappedCylinder(
      std::sqrt(square(p.x - cylinderX) + square(p.y + 34.0)) - 17.0, std::abs(p.z - 21.0) - 29.0);
  // Two rows of nine bolt holes through the flange, at y = +-92 outside the block's footprint.
  const double boltX = nearestInRow(p.x, 0.0, 27.5, 5);
  const double boltHole =
      cappedCylinder(std::sqrt(square(p.x - boltX) + square(std::abs(p.y) - 92.0)) - 4.0,
                     std::abs(p.z + 46.0) - 10.0);
  const double holes = std::min({mainBore, lowerBore, cylinderBore, boltHole});

  // Steel shafts in the long bores, with an air gap (8 and 5 units) to the bore walls, longer
  // than the block so their ends show.
  const double mainShaft = cappedCylinder(mainRadial - 13.0, p.x - 124.0);
  const double lowerShaft = cappedCylinder(lowerRadial - 6.0, p.x - 116.0);
  return {std::max(solid, -holes), std::min(mainShaft, lowerShaft)};
}

// How a signed distance becomes the fraction of a voxel covered: a linear ramp from 1 at half
// a voxel inside to 0 at half a voxel outside, the voxel width measured along the surface
// normal. For cubic voxels (in engine units) that width is the voxel size; otherwise it is
// |n * voxelSize| with n the unit normal from central differences, needed only on the thin
// shell where the ramp is not saturated.
class Ramp {
 public:
  explicit Ramp(const dvec3& voxelSize)
      : mVoxelSize(voxelSize),
        mCubic(std::abs(voxelSize.x - voxelSize.y) <= 1e-12 * voxelSize.x &&
               std::abs(voxelSize.x - voxelSize.z) <= 1e-12 * voxelSize.x),
        mSaturation(0.5 * std::max({voxelSize.x, voxelSize.y, voxelSize.z})) {}

  double fraction(double distance, const dvec3& p, double Distances::*material) const {
    if (distance >= mSaturation) return 0.0;
    if (distance <= -mSaturation) return 1.0;
    return std::clamp(0.5 - distance / normalWidth(p, material), 0.0, 1.0);
  }

  // Beyond this |distance| the fraction is 0 or 1 whatever the normal.
  double saturation() const { return mSaturation; }

 private:
  double normalWidth(const dvec3& p, double Distances::*material) const {
    if (mCubic) return mVoxelSize.x;
    constexpr double kStep = 1e-3;  // engine units; the features are >= 2 units
    const auto at = [&](const dvec3& q) { return engineDistances(q).*material; };
    const dvec3 gradient(at(p + dvec3(kStep, 0, 0)) - at(p - dvec3(kStep, 0, 0)),
                         at(p + dvec3(0, kStep, 0)) - at(p - dvec3(0, kStep, 0)),
                         at(p + dvec3(0, 0, kStep)) - at(p - dvec3(0, 0, kStep)));
    const double length = glm::length(gradient);
    if (length <= 0.0) return (mVoxelSize.x + mVoxelSize.y + mVoxelSize.z) / 3.0;
    return glm::length(gradient * mVoxelSize) / length;
  }

  dvec3 mVoxelSize;
  bool mCubic;
  double mSaturation;
};

// Voxel centre i of `count` in engine units. Written as an odd integer times a constant so
// that voxels i and count - 1 - i get exactly opposite coordinates.
double voxelCentre(int64_t i, int64_t count, double half) {
  return static_cast<double>(2 * i + 1 - count) * (half / static_cast<double>(count));
}

std::vector<double> axisCentres(int64_t count, double half) {
  std::vector<double> centres(static_cast<size_t>(count));
  for (int64_t i = 0; i < count; ++i) centres[static_cast<size_t>(i)] = voxelCentre(i, count, half);
  return centres;
}

// cos(2 pi |x| / period) per sample of one axis: the smooth density variation is separable,
// so it costs three table look-ups per voxel.
std::vector<double> cosineTable(const std::vector<double>& centres, double period) {
  std::vector<double> table(centres.size());
  for (size_t i = 0; i < centres.size(); ++i)
    table[i] = std::cos(2.0 * std::numbers::pi * std::abs(centres[i]) / period);
  return table;
}

}  // namespace

void fillEngine(Volume& volume, bool skipSaturatedRuns) {
  const Dims& n = volume.dims();
  const std::vector<double> xs = axisCentres(n.x, kHalfX);
  const std::vector<double> ys = axisCentres(n.y, kHalfY);
  const std::vector<double> zs = axisCentres(n.z, kHalfZ);
  const std::vector<double> castX = cosineTable(xs, 150.0);
  const std::vector<double> castY = cosineTable(ys, 90.0);
  const std::vector<double> castZ = cosineTable(zs, 110.0);
  const std::vector<double> steelX = cosineTable(xs, 96.0);
  const dvec3 voxelSize(2.0 * kHalfX / static_cast<double>(n.x),
                        2.0 * kHalfY / static_cast<double>(n.y),
                        2.0 * kHalfZ / static_cast<double>(n.z));
  const Ramp ramp(voxelSize);

  uint8_t* out = volume.samples<uint8_t>();
  for (int64_t k = 0; k < n.z; ++k) {
    const size_t kk = static_cast<size_t>(k);
    for (int64_t j = 0; j < n.y; ++j) {
      const size_t jj = static_cast<size_t>(j);
      uint8_t* row = out + volume.index(0, j, k);
      const auto store = [&](int64_t i, double cast, double steel) {
        const size_t ii = static_cast<size_t>(i);
        double value = 0.0;
        if (cast > 0.0)
          value += cast * (kEngineCastDensity + 7.0 * castX[ii] * castZ[kk] + 4.0 * castY[jj]);
        if (steel > 0.0) value += steel * (kEngineSteelDensity + 6.0 * steelX[ii]);
        // Cast and steel never overlap, but at coarse sizes both ramps can reach one voxel.
        row[i] = static_cast<uint8_t>(std::lround(std::min(value, 255.0)));
      };
      for (int64_t i = 0; i < n.x;) {
        const dvec3 p(xs[static_cast<size_t>(i)], ys[jj], zs[kk]);
        const Distances d = engineDistances(p);
        store(i, ramp.fraction(d.cast, p, &Distances::cast),
              ramp.fraction(d.steel, p, &Distances::steel));
        int64_t run = 0;
        if (skipSaturatedRuns) {
          // Both distances are 1-Lipschitz in p (min, max, |x| and the exact primitive
          // distances keep that), so a voxel m steps further along the row has |distance| >=
          // |d| - m * voxelSize.x: while that stays beyond the ramp, the voxel is fully air
          // or fully material and needs no distance evaluation. The margin absorbs rounding.
          constexpr double kMargin = 1e-6;
          const double clearance =
              std::min(std::abs(d.cast), std::abs(d.steel)) - ramp.saturation() - kMargin;
          if (clearance > 0.0)
            run = std::min(static_cast<int64_t>(clearance / voxelSize.x), n.x - 1 - i);
        }
        const double cast = d.cast < 0.0 ? 1.0 : 0.0;
        const double steel = d.steel < 0.0 ? 1.0 : 0.0;
        for (int64_t m = 1; m <= run; ++m) store(i + m, cast, steel);
        i += run + 1;
      }
    }
  }
}

}  // namespace sw::volume
