// The eye near and inside the volume (docs/shear-warp.md, "The extremes"): approaching a face,
// an edge and a corner from 10 voxels down to 1e-6 voxels, touching it and just crossing it,
// and the eye inside, on a slice and between slices. Oracles: the reference ray caster for
// the images (each bound sits below the lowest PSNR measured over its sweep, quoted beside
// it), finiteness of both images, and for shear-warp the bounded intermediate image that the
// magnification cap guarantees.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "extremes_support.h"

namespace sw {
namespace {

// Denser than test::marschnerLobbTf (the face sweep's TF since it was a unit test), so that
// the slices next to the eye, where Marschner-Lobb has material up to the faces, matter.
volume::TransferFunction faceSweepTf() {
  return volume::TransferFunction::parse(
      "0:0:0:0:0,0.3:0.2:0.3:1:0.05,0.6:1:0.8:0.3:0.2,1:1:1:1:0.5");
}

struct Approach {
  const char* feature;
  glm::dvec3 point;    // on the face, edge or corner, world units
  glm::dvec3 outward;  // unit normal of the approach
  glm::dvec3 target;   // where the eye looks
  double minPsnr;      // dB against the reference, below the sweep's lowest measured value
};

// Measured over distances 10, 1, 1e-2, 1e-4, 1e-6, 0 and -1e-6 voxels (PSNR, dB):
//   face   41.18 39.83 40.31 40.32 40.32 40.25 40.25
//   edge   28.48 22.34 24.70 24.82 23.29 23.35 24.44
//   corner 26.96 23.23 25.66 23.53 23.63 23.35 23.50
// The edge and the corner see Marschner-Lobb's rings obliquely and magnified, where q = 1
// gives fewer rays than the rings need: the edge at 1 voxel measures 22.3 / 25.0 / 30.7 dB
// at q = 1 / 2 / 4, and at 10 voxels 28.5 / 33.2 / 41.1 dB, so what the bounds hold is the
// method's resolution limit, steady all the way down to the face. Without the cap on
// front-slice magnification the far slices starve: with it removed the face sweep measures
// 35.2 dB at 10 voxels and 19.8 to 21.4 dB from 1 voxel inwards, which 38 dB catches.
std::vector<Approach> approaches(double h) {
  const double s = std::sqrt(0.5), t = std::sqrt(1.0 / 3.0);
  return {{"face", {0.05, 0.03, h}, {0, 0, 1}, {0.05, 0.03, -1.0}, 38.0},
          {"edge", {h, 0.03, h}, {s, 0, s}, {0.0, 0.03, 0.0}, 21.0},
          {"corner", {h, h, h}, {t, t, t}, {0.0, 0.0, 0.0}, 22.0}};
}

TEST(EyeNearTheVolume, ApproachingAFaceAnEdgeAndACornerStaysFiniteAndAccurate) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = faceSweepTf();
  const double voxel = volume.worldScale();
  for (const Approach& a : approaches(test::faceHalfDepth(volume))) {
    for (double distance : {10.0, 1.0, 1e-2, 1e-4, 1e-6, 0.0, -1e-6}) {
      CameraSpec camera;
      camera.eye = a.point + distance * voxel * a.outward;
      camera.center = a.target;
      camera.fovyDeg = 100.0;
      const std::string what = std::string(a.feature) + " at " + std::to_string(distance);
      for (const compositor::Factorization& f : test::planFor(volume, camera, 64, 64).parts) {
        EXPECT_TRUE(std::isfinite(f.sliceScale(0.0))) << what;
        // A pyramid's rays form a square of side 2 q D_ref around the eye's projection, so
        // the image stays bounded however close the eye comes (D_ref <= the volume's depth).
        EXPECT_LE(f.imageWidth, 4 * 41 + 8) << what;
        EXPECT_LE(f.imageHeight, 4 * 41 + 8) << what;
      }
      test::expectNearReference(what, volume, tf, camera, 64, 64, a.minPsnr);
    }
  }
}

// The eye at the centre lies exactly on slice 20 of every axis (a slice through the eye
// belongs to no pyramid), between slices, or 1e-6 voxels off a slice; looking along an axis,
// obliquely, and along the exact diagonal. Measured 41.73 to 44.76 dB in the middle, 24.22
// to 26.61 dB 1e-6 voxels inside a corner (where, as outside it, q = 1 is too few rays).
// This case found a bug: an eye within rounding of a slice (index 20 - 4e-16, say) made
// that slice the front of a pyramid 4e-16 voxels away, whose shear of 1e16 left double
// nothing to place slices with: 13.7 dB on slice 20 looking obliquely, 7.1 dB 1e-6 voxels
// off a slice in x with y and z on slices. planView now counts a slice that close as
// through the eye (eyeOnSliceTolerance in view_factorization.cpp).
TEST(EyeNearTheVolume, InsideOnASliceAndBetweenSlicesMatchesTheReference) {
  const volume::Volume volume = test::marschnerLobb();
  const volume::TransferFunction tf = faceSweepTf();
  const double voxel = volume.worldScale();
  const struct {
    const char* name;
    glm::dvec3 eye;
    double minPsnr;
  } eyes[] = {{"on slice 20 of every axis", {0.0, 0.0, 0.0}, 40.0},
              {"between slices", {0.5 * voxel, 0.5 * voxel, 0.5 * voxel}, 40.0},
              {"1e-6 voxels off a slice", {1e-6 * voxel, 3.0 * voxel, -2.0 * voxel}, 40.0},
              {"1e-6 voxels inside a corner",
               glm::dvec3(test::faceHalfDepth(volume) - 1e-6 * voxel), 23.0}};
  const glm::dvec3 directions[] = {{0, 0, -1}, {0.3, -0.2, -1.0}, {-1, -1, -1}};
  for (const auto& e : eyes) {
    for (const glm::dvec3& direction : directions) {
      CameraSpec camera;
      camera.eye = e.eye;
      camera.center = e.eye + glm::normalize(direction);
      camera.fovyDeg = 90.0;
      const std::string what = std::string("inside, ") + e.name + ", looking " +
                               std::to_string(direction.x) + "," + std::to_string(direction.y);
      test::expectNearReference(what, volume, tf, camera, 64, 64, e.minPsnr);
    }
  }
}

}  // namespace
}  // namespace sw
