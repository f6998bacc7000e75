#pragma once
// One picture of a whole installation for a frame: every pipe's image placed as its screen
// sits in the room, a CAVE unfolded into a cross (front in the middle, left and right walls
// beside it, floor below, ceiling above, back wall at the far right), a tiled wall as its
// tiles. One montage per eye (left, right, mono), since stereo pairs overlap on the walls.
//
// Screens are classified by the room axis their normal is closest to; within a class, tiles
// are ordered by their centres along the screen's up (top first) and right axes.

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "core/image.h"

namespace sw::pipes {

struct MontageTile {
  const Image* image = nullptr;
  glm::dvec3 centreRoom{0.0}, rightRoom{1.0, 0.0, 0.0}, upRoom{0.0, 1.0, 0.0},
      normalRoom{0.0, 0.0, 1.0};
  std::string label;  // drawn in the tile's top-left corner (the pipe's name)
};

// How a montage is drawn. By default it is a picture for a person: opaque (a pipe image's
// rgb is already over the display's background, so its alpha only matters to comparisons),
// gaps and empty cells in a neutral grey, each tile labelled.
struct MontageStyle {
  bool keepAlpha = false;  // true: tiles keep alpha = accumulated opacity, gaps are alpha 0
  bool labels = true;
  glm::vec3 gapColour{0.3f, 0.3f, 0.3f};
};

// The tiles laid out. A 2-pixel gap separates the walls of a CAVE so their seams stay
// visible.
Image montage(const std::vector<MontageTile>& tiles, const MontageStyle& style = {});

// A copy of a pipe image with alpha 1 everywhere: what a display shows, for a PNG any image
// viewer draws as the screen did.
Image opaqueCopy(const Image& image);

}  // namespace sw::pipes
