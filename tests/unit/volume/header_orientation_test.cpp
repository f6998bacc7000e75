// Tests of the header orientation (docs/orientation.md): each format's voxel-to-RAS map and
// the reordering `--orientation header` makes. Oracles: maps worked out by hand from the header
// numbers (LPS negates x and y; nifti1.h's quaternion formula for a 90-degree turn); for the
// reordering, the defining property itself, checked voxel by voxel: each reordered voxel
// holds the sample of the file voxel at the same RAS position, and the reordered map's axes
// point along +x (left), +y (superior), +z (anterior) of the world. Every coordinate here is
// a small multiple of 0.25 or an exact product of such, so the comparisons are exact
// (EXPECT_EQ), except the quaternion, whose sqrt(0.5) rounds: 1e-12 there.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <glm/matrix.hpp>
#include <string>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/volume_loader.h"
#include "volume/world_axes.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::errorOf;
using test::writeText;
using testing::HasSubstr;

RasFromVoxel mapOf(glm::dvec3 x, glm::dvec3 y, glm::dvec3 z, glm::dvec3 origin = {}) {
  RasFromVoxel map;
  map.axes = glm::dmat3(x, y, z);
  map.originRas = origin;
  return map;
}

// A 3x4x5 uint8 volume whose sample is its linear index, carrying `map`.
Volume indexed(const RasFromVoxel& map) {
  Volume volume(SampleType::kUint8, Dims{3, 4, 5}, glm::dvec3(1.0));
  for (int64_t i = 0; i < volume.voxelCount(); ++i)
    volume.samples<uint8_t>()[i] = static_cast<uint8_t>(i);
  volume.info.rasFromVoxel = map;
  volume.finalize();
  return volume;
}

// The defining property of the reordering (see the file comment).
void expectOnWorldAxes(const RasFromVoxel& map) {
  const Volume file = indexed(map);
  const AxisOrder order = axisOrderFromHeader(map, "test");
  const Volume reordered = reorderAxes(file, order);
  ASSERT_TRUE(reordered.info.rasFromVoxel);
  const RasFromVoxel& ordered = *reordered.info.rasFromVoxel;
  const glm::dmat3 world = worldFromRas() * ordered.axes;
  for (int n = 0; n < 3; ++n)
    for (int c = 0; c < 3; ++c)
      if (c == n) {
        EXPECT_GT(world[n][c], 0.0) << "axis " << n;
      } else {
        EXPECT_EQ(world[n][c], 0.0) << "axis " << n << " component " << c;
      }
  // World axes are right-handed, so every reordered grid is; a mirrored file gets there by an
  // odd number of flips and swaps of its samples, which the voxel check below sees.
  EXPECT_GT(glm::determinant(ordered.axes), 0.0);
  const Dims& d = reordered.dims();
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const glm::dvec3 ras = ordered.pointRas(glm::dvec3(i, j, k));
        // The file index at that RAS position: solve map.axes * f = ras - origin.
        const glm::dvec3 f = glm::inverse(map.axes) * (ras - map.originRas);
        const int64_t fileIndex =
            file.index(std::llround(f.x), std::llround(f.y), std::llround(f.z));
        ASSERT_EQ(reordered.samples<uint8_t>()[reordered.index(i, j, k)],
                  file.samples<uint8_t>()[fileIndex])
            << i << "," << j << "," << k;
      }
}

TEST(RasFromVoxel, LpsNegatesXAndY) {
  const RasFromVoxel map =
      rasFromLps(glm::dmat3(glm::dvec3(0.5, 0, 0), glm::dvec3(0, 0.75, 0), glm::dvec3(0, 0, 2)),
                 glm::dvec3(10, 20, 30));
  EXPECT_EQ(map.axes[0], glm::dvec3(-0.5, 0, 0));
  EXPECT_EQ(map.axes[1], glm::dvec3(0, -0.75, 0));
  EXPECT_EQ(map.axes[2], glm::dvec3(0, 0, 2));
  EXPECT_EQ(map.originRas, glm::dvec3(-10, -20, 30));
  EXPECT_EQ(axisCodes(map), "LPS");
}

TEST(RasFromVoxel, NiftiQuaternionOfAQuarterTurnAboutSuperior) {
  // b = c = 0, d = sin(45 deg): R turns x onto y and y onto -x; qfac -1 negates the z column.
  const RasFromVoxel map = niftiQuaternionForm(glm::dvec3(0, 0, std::sqrt(0.5)),
                                               glm::dvec3(1, 2, 3), glm::dvec3(2, 3, 4), -1.0);
  const glm::dvec3 expected[3] = {{0, 2, 0}, {-3, 0, 0}, {0, 0, -4}};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(map.axes[a][c], expected[a][c], 1e-12);
  EXPECT_EQ(map.originRas, glm::dvec3(1, 2, 3));
  EXPECT_EQ(axisCodes(map), "ALI");
  EXPECT_THAT(rasFromVoxelText(map), HasSubstr("mirrored"));
}

TEST(WorldAxes, RasLpsMirroredAndPermutedHeadersLandOnWorldAxes) {
  expectOnWorldAxes(mapOf({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 6, 7}));        // RAS
  expectOnWorldAxes(mapOf({-1, 0, 0}, {0, -1, 0}, {0, 0, 1.5}));               // LPS
  expectOnWorldAxes(mapOf({-1, 0, 0}, {0, 1, 0}, {0, 0, 1}));                  // LAS: mirrored
  expectOnWorldAxes(mapOf({0, 0, 1.25}, {1, 0, 0}, {0, -0.5, 0}, {1, 2, 3}));  // permuted
  expectOnWorldAxes(mapOf({0, 2, 0}, {0, 0, -1}, {-1, 0, 0}));                 // permuted, mirrored
}

TEST(WorldAxes, OrderOfARasHeaderByHand) {
  // world x = -R: file x flipped; world y = S: file z; world z = A: file y.
  const AxisOrder order = axisOrderFromHeader(mapOf({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), "test");
  EXPECT_EQ(order.fileAxis, (std::array<int, 3>{0, 2, 1}));
  EXPECT_EQ(order.flip, (std::array<bool, 3>{true, false, false}));
  EXPECT_EQ(order.tiltDeg, 0.0);
  EXPECT_EQ(orderedDims(Dims{3, 4, 5}, order), (Dims{3, 5, 4}));
  EXPECT_EQ(orderedSpacing(glm::dvec3(1, 2, 3), order), glm::dvec3(1, 3, 2));
}

TEST(WorldAxes, ASmallTiltIsDroppedWithANoteALargeOneIsRefused) {
  const auto turned = [](double deg) {
    const double r = deg * 3.14159265358979323846 / 180.0;
    return mapOf({std::cos(r), std::sin(r), 0}, {-std::sin(r), std::cos(r), 0}, {0, 0, 1});
  };
  const AxisOrder small = axisOrderFromHeader(turned(10.0), "tilted.nii");
  EXPECT_NEAR(small.tiltDeg, 10.0, 1e-9);
  EXPECT_THAT(droppedTiltNote(small), HasSubstr("tilted 10 degrees"));
  EXPECT_THAT(axisOrderClause(small), HasSubstr("not rendered"));
  EXPECT_EQ(droppedTiltNote(axisOrderFromHeader(turned(0.0), "x")), "");
  EXPECT_THAT(errorOf([&] { axisOrderFromHeader(turned(30.0), "tilted.nii"); }),
              HasSubstr("tilted.nii: --orientation header: the header's axes are tilted 30 "
                        "degrees"));
  // 45 degrees exactly would be a tie; 46 puts both in-plane axes nearest one world axis.
  EXPECT_THAT(errorOf([&] {
                axisOrderFromHeader(mapOf({1, 1, 0}, {1, 0.9, 0}, {0, 0, 1}), "oblique.nrrd");
              }),
              HasSubstr("both point most along world x (left)"));
  EXPECT_THAT(errorOf([&] {
                axisOrderFromHeader(mapOf({0, 0, 0}, {0, 1, 0}, {0, 0, 1}), "z");
              }),
              HasSubstr("voxel axis 0 has no direction"));
}

TEST(HeaderOrientation, NrrdSpacesGiveTheirRasMap) {
  test::ScratchDir dir;
  const std::string body =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
      "space directions: (0.5,0,0) (0,0.75,0) (0,0,2)\nspace origin: (1,2,3)\n";
  const std::string samples(8, '\1');
  writeText(dir.file("lps.nrrd"), body + "space: left-posterior-superior\n\n" + samples);
  writeText(dir.file("ras.nrrd"), body + "space: RAS\n\n" + samples);
  writeText(dir.file("scanner.nrrd"), body + "space: scanner-xyz\n\n" + samples);
  const Volume lps = loadVolume(dir.file("lps.nrrd"), quiet());
  ASSERT_TRUE(lps.info.rasFromVoxel);
  EXPECT_EQ(*lps.info.rasFromVoxel, mapOf({-0.5, 0, 0}, {0, -0.75, 0}, {0, 0, 2}, {-1, -2, 3}));
  const Volume ras = loadVolume(dir.file("ras.nrrd"), quiet());
  ASSERT_TRUE(ras.info.rasFromVoxel);
  EXPECT_EQ(*ras.info.rasFromVoxel, mapOf({0.5, 0, 0}, {0, 0.75, 0}, {0, 0, 2}, {1, 2, 3}));
  EXPECT_FALSE(loadVolume(dir.file("scanner.nrrd"), quiet()).info.rasFromVoxel)
      << "scanner-xyz is not an anatomical space";
}

TEST(HeaderOrientation, MetaImageIsLpsAxisByAxis) {
  test::ScratchDir dir;
  // TransformMatrix lists axis 0's direction first: axis 0 runs along LPS y (posterior).
  writeText(dir.file("a.mha"),
            "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = 0.5 1 2\n"
            "TransformMatrix = 0 1 0 1 0 0 0 0 1\nOffset = 1 2 3\nElementType = MET_UCHAR\n"
            "ElementDataFile = LOCAL\n" +
                std::string(8, '\1'));
  const Volume v = loadVolume(dir.file("a.mha"), quiet());
  ASSERT_TRUE(v.info.rasFromVoxel);
  EXPECT_EQ(*v.info.rasFromVoxel, mapOf({0, -0.5, 0}, {-1, 0, 0}, {0, 0, 2}, {-1, -2, 3}));
}

TEST(HeaderOrientation, HeaderOrientationReordersOnLoadAndNrrdKeepsTheMap) {
  test::ScratchDir dir;
  // LPS storage of a 2x3x4 grid with samples 0..23.
  std::string samples;
  for (int i = 0; i < 24; ++i) samples += static_cast<char>(i);
  writeText(dir.file("lps.nrrd"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 3 4\nencoding: raw\n"
            "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n\n" +
                samples);
  LoadOptions header = quiet();
  header.orientation = Orientation::kHeader;
  const Volume v = loadVolume(dir.file("lps.nrrd"), header);
  // File x = L is world x; file z = S is world y; file y = P is world z flipped.
  EXPECT_EQ(v.dims(), (Dims{2, 4, 3}));
  // Reordered (i, j, k) is file (i, 2 - k, j), linear i + 2 (2 - k) + 6 j.
  EXPECT_EQ(v.samples<uint8_t>()[v.index(1, 0, 0)], 5);   // file (1, 2, 0)
  EXPECT_EQ(v.samples<uint8_t>()[v.index(0, 1, 0)], 10);  // file (0, 2, 1)
  EXPECT_EQ(v.samples<uint8_t>()[v.index(0, 0, 2)], 0);   // file (0, 0, 0)
  EXPECT_THAT(v.info.note, HasSubstr("orientation header: world x = +file x"));
  EXPECT_THAT(v.info.orientation, HasSubstr("applied: --orientation header"));
  // The NRRD written from it reads back with the same RAS map and samples.
  writeNrrd(v, dir.file("out.nrrd"), NrrdWriteOptions{});
  const Volume back = loadVolume(dir.file("out.nrrd"), quiet());
  ASSERT_TRUE(back.info.rasFromVoxel);
  EXPECT_EQ(*back.info.rasFromVoxel, *v.info.rasFromVoxel);
  EXPECT_EQ(back.spacing(), v.spacing());
  EXPECT_EQ(std::string(static_cast<const char*>(back.data()), 24),
            std::string(static_cast<const char*>(v.data()), 24));
}

TEST(HeaderOrientation, AVolumeWithoutOneIsOneClearError) {
  LoadOptions header = quiet();
  header.orientation = Orientation::kHeader;
  EXPECT_THAT(errorOf([&] { describeVolume("synthetic:sphere:8x8x8", header); }),
              HasSubstr("synthetic:sphere:8x8x8: --orientation header: this synthetic volume "
                        "has no anatomical orientation in its header; use --orientation voxel"));
  test::ScratchDir dir;
  writeText(dir.file("plain.nrrd"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"
            "spacings: 1 1 1\n\n\1");
  EXPECT_THAT(errorOf([&] { describeVolume(dir.file("plain.nrrd"), header); }),
              HasSubstr("this nrrd volume has no anatomical orientation"));
}

}  // namespace
}  // namespace sw::volume
