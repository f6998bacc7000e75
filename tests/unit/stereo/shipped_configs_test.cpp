// The seven configurations shipped in config/: each loads, expands to the stated pipes and
// screens, and every pipe sees the volume at frame 0 (the configs place it so). The CAVE
// walls are written with exact corners, so shared edges are compared bit for bit.

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <ostream>
#include <string>

#include "core/camera_spec.h"
#include "stereo/check_report.h"
#include "stereo/display_config.h"

namespace sw::stereo {
namespace {

std::string shipped(const std::string& name) {
  return std::string(SW_SOURCE_DIR) + "/config/" + name;
}

struct Expected {
  const char* file;
  size_t pipes;
  size_t screens;
};

// Names the case in test output (and in ctest's test names) by its file.
void PrintTo(const Expected& expected, std::ostream* out) { *out << expected.file; }

class ShippedConfig : public ::testing::TestWithParam<Expected> {};

TEST_P(ShippedConfig, LoadsWithItsPipesAndEveryPipeSeesTheVolume) {
  const Expected expected = GetParam();
  const DisplayConfig config = loadDisplayConfig(shipped(expected.file));
  EXPECT_EQ(config.pipes.size(), expected.pipes);
  EXPECT_EQ(config.screens.size(), expected.screens);
  EXPECT_EQ(config.groupCount, static_cast<int>(expected.pipes));
  for (const PipeCheck& check : checkReport(config, 0)) {
    SCOPED_TRACE(check.pipe);
    EXPECT_NO_THROW(validateCamera(check.camera));
    EXPECT_GT(check.eyeDistance, 0.0);
    EXPECT_EQ(check.outputFile, check.pipe + ".png");
    // The CAVE ceiling looks up, away from a volume below the eyes; every other screen was
    // placed to show it.
    if (check.screen != "ceiling") {
      EXPECT_TRUE(check.seesVolume);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Config, ShippedConfig,
                         ::testing::Values(Expected{"desktop-mono.toml", 1, 1},
                                           Expected{"desktop-stereo.toml", 2, 1},
                                           Expected{"powerwall-2x2-stereo.toml", 8, 4},
                                           Expected{"cave-4wall-stereo.toml", 8, 4},
                                           Expected{"cave-5wall-stereo.toml", 10, 5},
                                           Expected{"desktop-stereo-window.toml", 2, 1},
                                           Expected{"powerwall-2x2-window.toml", 8, 4}),
                         [](const ::testing::TestParamInfo<Expected>& param) {
                           std::string name = param.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

const Screen& named(const DisplayConfig& config, const std::string& name) {
  for (const Screen& screen : config.screens)
    if (screen.name == name) return screen;
  ADD_FAILURE() << "no screen " << name;
  return config.screens.front();
}

// Two segments are the same edge when their end points agree exactly, in either order.
void expectSameEdge(const glm::dvec3& a0, const glm::dvec3& a1, const glm::dvec3& b0,
                    const glm::dvec3& b1) {
  EXPECT_TRUE((a0 == b0 && a1 == b1) || (a0 == b1 && a1 == b0))
      << "(" << a0.x << "," << a0.y << "," << a0.z << ")-(" << a1.x << "," << a1.y << "," << a1.z
      << ") vs (" << b0.x << "," << b0.y << "," << b0.z << ")-(" << b1.x << "," << b1.y << ","
      << b1.z << ")";
}

// Oracle: exact equality, because the file gives every corner as a short decimal that the
// loader carries through unchanged (corner form, upper-right = LR + UL - LL in binary
// arithmetic on values like 1.5 and 3 is exact).
TEST(ShippedConfig, Cave4WallsShareTheirEdgesExactly) {
  const DisplayConfig config = loadDisplayConfig(shipped("cave-4wall-stereo.toml"));
  const Screen& front = named(config, "front");
  const Screen& left = named(config, "left");
  const Screen& right = named(config, "right");
  const Screen& floor = named(config, "floor");
  // Front's left edge is the left wall's right edge, and so on around the cube.
  expectSameEdge(front.lowerLeftRoom, front.upperLeftRoom, left.lowerRightRoom,
                 left.upperRightRoom());
  expectSameEdge(front.lowerRightRoom, front.upperRightRoom(), right.lowerLeftRoom,
                 right.upperLeftRoom);
  expectSameEdge(front.lowerLeftRoom, front.lowerRightRoom, floor.upperLeftRoom,
                 floor.upperRightRoom());
  expectSameEdge(left.lowerLeftRoom, left.lowerRightRoom, floor.lowerLeftRoom, floor.upperLeftRoom);
  expectSameEdge(right.lowerLeftRoom, right.lowerRightRoom, floor.upperRightRoom(),
                 floor.lowerRightRoom);
  // Every wall faces the inside of the cube.
  for (const Screen& wall : config.screens) {
    const glm::dvec3 toCentre = glm::dvec3(0.0, 1.5, 0.0) - wall.centreRoom();
    EXPECT_GT(glm::dot(toCentre, wall.normalRoom()), 0.0) << wall.name;
  }
}

TEST(ShippedConfig, Cave5CeilingMeetsTheFrontWall) {
  const DisplayConfig config = loadDisplayConfig(shipped("cave-5wall-stereo.toml"));
  const Screen& front = named(config, "front");
  const Screen& ceiling = named(config, "ceiling");
  expectSameEdge(front.upperLeftRoom, front.upperRightRoom(), ceiling.lowerLeftRoom,
                 ceiling.lowerRightRoom);
}

}  // namespace
}  // namespace sw::stereo
