#pragma once
// TfEditor: the transfer function's control points drawn over the volume's histogram, in an
// ImGui canvas: x is the normalised scalar v in [0, 1], y the opacity a (docs/rendering-
// contract.md), each point a dot in its own colour, the opacity curve through them and the
// colour ramp in a strip below. Left click on empty canvas adds a point (coloured as the
// function is there), left drag moves one (v held between its neighbours, so the points stay
// sorted), right click deletes one (the last one stays). The histogram is drawn with log
// counts, so a large background peak does not flatten everything else.

#include <cstdint>
#include <vector>

#include "volume/transfer_function.h"

namespace sw::tools {

class TfEditor {
 public:
  // Draws the canvas in the current ImGui window; true when `points` changed.
  bool draw(std::vector<volume::TfPoint>& points, const std::vector<int64_t>& histogram);
  // The point being edited (its colour and opacity fields), or -1.
  int selected() const { return mSelected; }
  void select(int point) { mSelected = point; }

 private:
  int mSelected = -1;
  int mDragging = -1;
};

}  // namespace sw::tools
