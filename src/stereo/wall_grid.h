#pragma once
// A tiled wall: rows x cols screens of equal size on one rectangle, separated by bezels.
// `bezel` is the full inactive width between the active areas of two neighbouring tiles
// (what a ruler measures from the last pixel of one tile to the first of the next), metres;
// the wall's outer border carries none, so the overall active area is
//   width  = cols * tileWidth  + (cols - 1) * bezel
//   height = rows * tileHeight + (rows - 1) * bezel.
// Tile (r, c) is named "<wall>-r<r>c<c>"; row 0 is the top row and column 0 the left
// column, as the viewer in front of the wall sees them (the order of image rows).

#include <string>
#include <vector>

#include "stereo/screen.h"

namespace sw::stereo {

struct WallGrid {
  int rows = 1;
  int cols = 1;
  double bezel = 0.0;  // metres, >= 0
};

std::string tileName(const std::string& wallName, int row, int col);

// The tiles of a wall whose overall active area is `overall` (its name names the tiles), in
// row-major order (index row * cols + col). Requires rows, cols >= 1, bezel >= 0, and a
// bezel narrow enough to leave every tile a positive size (tileSizeFits).
std::vector<Screen> wallTiles(const Screen& overall, const WallGrid& grid);

// Whether the bezels leave each tile a positive width and height.
bool tileSizeFits(double overallWidth, double overallHeight, const WallGrid& grid);

// The overall active area's width (or height) from the tile's width (or height).
double overallExtent(double tileExtent, int count, double bezel);

}  // namespace sw::stereo
