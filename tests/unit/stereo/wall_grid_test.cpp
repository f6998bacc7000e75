// The tiled-wall generator. Oracle: tile corners written out by hand for a 2 x 3 wall with
// bezels (x = col * (tile + bezel), rows counted from the top); tolerance 1e-15 m, a few
// ulps of the fractions of the overall edges the tiles are laid out by.

#include "stereo/wall_grid.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace sw::stereo {
namespace {

void expectVec(const glm::dvec3& actual, const glm::dvec3& expected) {
  EXPECT_NEAR(actual.x, expected.x, 1e-15);
  EXPECT_NEAR(actual.y, expected.y, 1e-15);
  EXPECT_NEAR(actual.z, expected.z, 1e-15);
}

TEST(WallGrid, TilesSitAtTileSizePlusBezelFromTheTopLeft) {
  const double tw = 1.2, th = 0.675, b = 0.01;
  const double width = overallExtent(tw, 3, b);
  const double height = overallExtent(th, 2, b);
  EXPECT_DOUBLE_EQ(width, 3 * 1.2 + 2 * 0.01);
  const Screen overall = screenFromCorners("pw", {0, 0, -1}, {width, 0, -1}, {0, height, -1});
  const auto tiles = wallTiles(overall, WallGrid{2, 3, b});
  ASSERT_EQ(tiles.size(), 6u);
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 3; ++col) {
      const Screen& tile = tiles[static_cast<size_t>(row * 3 + col)];
      SCOPED_TRACE(tile.name);
      EXPECT_EQ(tile.name, "pw-r" + std::to_string(row) + "c" + std::to_string(col));
      const double x0 = col * (tw + b);
      const double y0 = (1 - row) * (th + b);  // row 0 is the top row
      expectVec(tile.lowerLeftRoom, {x0, y0, -1});
      expectVec(tile.lowerRightRoom, {x0 + tw, y0, -1});
      expectVec(tile.upperLeftRoom, {x0, y0 + th, -1});
      EXPECT_NEAR(tile.width(), tw, 1e-15);
      EXPECT_NEAR(tile.height(), th, 1e-15);
    }
  }
  // The gap between neighbours' active areas is exactly one bezel.
  EXPECT_NEAR(tiles[1].lowerLeftRoom.x - tiles[0].lowerRightRoom.x, b, 1e-15);
  EXPECT_NEAR(tiles[0].lowerLeftRoom.y - tiles[3].upperLeftRoom.y, b, 1e-15);
  // Tiles on the border lie exactly on the overall rectangle.
  EXPECT_EQ(tiles[3].lowerLeftRoom, overall.lowerLeftRoom);
  EXPECT_EQ(tiles[0].upperLeftRoom, overall.upperLeftRoom);
}

TEST(WallGrid, TilesFollowATurnedWall) {
  // A wall facing +x (heading 90): tiles run along -z as the viewer sees left to right.
  const Screen overall = screenFromCentre("side", {-2, 1, 0}, 2.0, 1.0, 90.0, 0, 0);
  const auto tiles = wallTiles(overall, WallGrid{1, 2, 0.0});
  ASSERT_EQ(tiles.size(), 2u);
  expectVec(tiles[0].lowerLeftRoom, {-2, 0.5, 1});
  expectVec(tiles[0].lowerRightRoom, {-2, 0.5, 0});
  expectVec(tiles[1].lowerRightRoom, {-2, 0.5, -1});
  EXPECT_EQ(tiles[0].normalRoom(), overall.normalRoom());
  // Without bezels neighbours share their edge exactly.
  EXPECT_EQ(tiles[0].lowerRightRoom, tiles[1].lowerLeftRoom);
}

TEST(WallGrid, OneByOneIsTheOverallRectangle) {
  const Screen overall =
      screenFromCorners("one", {0.1, 0.2, 0.3}, {1.7, 0.2, 0.3}, {0.1, 1.1, 0.3});
  const auto tiles = wallTiles(overall, WallGrid{1, 1, 0.05});
  ASSERT_EQ(tiles.size(), 1u);
  EXPECT_EQ(tiles[0].lowerLeftRoom, overall.lowerLeftRoom);
  EXPECT_EQ(tiles[0].lowerRightRoom, overall.lowerRightRoom);
  EXPECT_EQ(tiles[0].upperLeftRoom, overall.upperLeftRoom);
  EXPECT_EQ(tiles[0].name, "one-r0c0");
}

TEST(WallGrid, BezelsMustLeaveRoomForTiles) {
  EXPECT_TRUE(tileSizeFits(1.0, 1.0, WallGrid{2, 2, 0.99}));
  EXPECT_FALSE(tileSizeFits(1.0, 1.0, WallGrid{2, 2, 1.0}));
  EXPECT_FALSE(tileSizeFits(1.0, 0.5, WallGrid{3, 1, 0.25}));
}

}  // namespace
}  // namespace sw::stereo
