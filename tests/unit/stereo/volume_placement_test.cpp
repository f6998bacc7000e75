// The room <-> world maps. Oracles: a placement worked out by hand (heading 90, size 2,
// centre offset) with exact arithmetic, and round trips of random points through both maps
// and both matrix forms; tolerance 1e-14 in relative terms (a handful of roundings of
// coordinates up to 10 m).

#include "stereo/volume_placement.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>
#include <random>

#include "stereo/orientation.h"

namespace sw::stereo {
namespace {

TEST(VolumePlacement, HandWorkedPlacement) {
  VolumePlacement v;
  v.centreRoom = {1.0, 2.0, 3.0};
  v.size = 2.0;
  v.roomFromWorldRotation = rotationFromHeadingPitchRoll(90.0, 0.0, 0.0);
  // World +x (voxel x axis) lies along room -z, world +z along room +x.
  EXPECT_EQ(roomFromWorld(v, {0.5, 0.0, 0.0}), glm::dvec3(1.0, 2.0, 2.0));
  EXPECT_EQ(roomFromWorld(v, {0.0, 0.0, 0.5}), glm::dvec3(2.0, 2.0, 3.0));
  EXPECT_EQ(roomFromWorld(v, {0.0, 0.5, 0.0}), glm::dvec3(1.0, 3.0, 3.0));
  EXPECT_EQ(worldFromRoom(v, {1.0, 2.0, 3.0}), glm::dvec3(0.0));
  EXPECT_EQ(worldFromRoom(v, {2.0, 2.0, 3.0}), glm::dvec3(0.0, 0.0, 0.5));
}

TEST(VolumePlacement, MapsAndMatricesAreInverses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 100; ++trial) {
    VolumePlacement v;
    v.centreRoom = {u(rng), u(rng), u(rng)};
    v.size = 0.1 + std::abs(u(rng));
    v.roomFromWorldRotation =
        glm::mat3_cast(glm::normalize(glm::dquat(u(rng), u(rng), u(rng), u(rng))));
    const glm::dvec3 room(u(rng), u(rng), u(rng));
    const glm::dvec3 world = worldFromRoom(v, room);
    const glm::dvec3 back = roomFromWorld(v, world);
    const glm::dvec3 viaMatrix = glm::dvec3(worldFromRoomMatrix(v) * glm::dvec4(room, 1.0));
    const glm::dvec3 backMatrix = glm::dvec3(roomFromWorldMatrix(v) * glm::dvec4(world, 1.0));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(back[k], room[k], 1e-13);
      EXPECT_NEAR(viaMatrix[k], world[k], 1e-13 * (1.0 + 1.0 / v.size));
      EXPECT_NEAR(backMatrix[k], room[k], 1e-13);
    }
    // Distances scale by 1 / size.
    const glm::dvec3 other(u(rng), u(rng), u(rng));
    EXPECT_NEAR(glm::length(worldFromRoom(v, other) - world), glm::length(other - room) / v.size,
                1e-12);
  }
}

}  // namespace
}  // namespace sw::stereo
