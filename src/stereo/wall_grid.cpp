#include "stereo/wall_grid.h"

#include "core/check.h"

namespace sw::stereo {

std::string tileName(const std::string& wallName, int row, int col) {
  return wallName + "-r" + std::to_string(row) + "c" + std::to_string(col);
}

double overallExtent(double tileExtent, int count, double bezel) {
  return count * tileExtent + (count - 1) * bezel;
}

bool tileSizeFits(double overallWidth, double overallHeight, const WallGrid& grid) {
  return overallWidth - (grid.cols - 1) * grid.bezel > 0.0 &&
         overallHeight - (grid.rows - 1) * grid.bezel > 0.0;
}

std::vector<Screen> wallTiles(const Screen& overall, const WallGrid& grid) {
  SW_CHECK_GE(grid.rows, 1);
  SW_CHECK_GE(grid.cols, 1);
  SW_CHECK_GE(grid.bezel, 0.0);
  SW_CHECK(tileSizeFits(overall.width(), overall.height(), grid));
  // Tiles are laid out by fractions of the overall edges rather than unit vectors times
  // lengths, so that a 1 x 1 wall is its overall rectangle exactly and tile corners on the
  // outer border lie exactly on it.
  const glm::dvec3 acrossRoom = overall.lowerRightRoom - overall.lowerLeftRoom;
  const glm::dvec3 upRoom = overall.upperLeftRoom - overall.lowerLeftRoom;
  const double width = overall.width();
  const double height = overall.height();
  const double tileWidth = (width - (grid.cols - 1) * grid.bezel) / grid.cols;
  const double tileHeight = (height - (grid.rows - 1) * grid.bezel) / grid.rows;
  auto fractionX = [&](int col, bool rightEdge) {
    if (col == 0 && !rightEdge) return 0.0;
    if (col == grid.cols - 1 && rightEdge) return 1.0;
    return (col * (tileWidth + grid.bezel) + (rightEdge ? tileWidth : 0.0)) / width;
  };
  auto fractionY = [&](int rowFromBottom, bool topEdge) {
    if (rowFromBottom == 0 && !topEdge) return 0.0;
    if (rowFromBottom == grid.rows - 1 && topEdge) return 1.0;
    return (rowFromBottom * (tileHeight + grid.bezel) + (topEdge ? tileHeight : 0.0)) / height;
  };
  std::vector<Screen> tiles;
  tiles.reserve(static_cast<size_t>(grid.rows) * static_cast<size_t>(grid.cols));
  for (int row = 0; row < grid.rows; ++row) {
    const int rowFromBottom = grid.rows - 1 - row;
    for (int col = 0; col < grid.cols; ++col) {
      const double x0 = fractionX(col, false);
      const double x1 = fractionX(col, true);
      const double y0 = fractionY(rowFromBottom, false);
      const double y1 = fractionY(rowFromBottom, true);
      const glm::dvec3 base = overall.lowerLeftRoom + x0 * acrossRoom + y0 * upRoom;
      tiles.push_back(screenFromCorners(tileName(overall.name, row, col), base,
                                        overall.lowerLeftRoom + x1 * acrossRoom + y0 * upRoom,
                                        overall.lowerLeftRoom + x0 * acrossRoom + y1 * upRoom));
    }
  }
  return tiles;
}

}  // namespace sw::stereo
