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
};

// The tiles laid out, background black with alpha 0 where no screen is. A 2-pixel gap
// separates the walls of a CAVE so their seams stay visible.
Image montage(const std::vector<MontageTile>& tiles);

}  // namespace sw::pipes
