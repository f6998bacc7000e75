#pragma once
// A 5x7 pixel font for the labels drawn into montages (the pipe name on each tile), so a
// picture says which screen and eye each tile is without an external font library. It
// covers what config names use: letters (drawn as capitals), digits and - _ . : / and space;
// any other character draws as a box.

#include <glm/vec3.hpp>
#include <string_view>

#include "core/image.h"

namespace sw::pipes {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` image pixels, on
// a dark backing box one font pixel wider on every side so it reads on any picture. Clipped
// to the image; alpha of the touched pixels becomes 1.
void drawLabel(Image& image, int x, int y, std::string_view text, int scale,
               const glm::vec3& colour);

// Width in image pixels of `text` drawn at `scale`, backing box included.
int labelWidth(std::string_view text, int scale);

}  // namespace sw::pipes
