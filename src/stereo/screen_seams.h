#pragma once
// Seams between screens: where two screens meet, their edges must coincide (a CAVE corner, a
// tiled wall without bezels) or be clearly apart. A mismatch of a few millimetres is almost
// always a typing error in the configuration and shows as a visible crack or a doubled strip
// of picture, so it is reported rather than rendered.
// - Two edges "nearly share" when they run along each other for more than kSeamReach with
//   at most kSeamReach between them. They share the edge when they are within
//   kSeamTolerance everywhere along it; between the two they leave a gap (each screen stops
//   short of the other), an overlap (one passes the other), or a misalignment (the offset
//   runs neither into nor away from either screen).
// - Two screens in one plane (parallel within 1e-9 in the cosine, every corner of one within
//   kSeamTolerance of the other's plane) must not overlap in area by more than
//   kSeamTolerance across.
// Distances are metres, in the room frame.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stereo/screen.h"

namespace sw::stereo {

inline constexpr double kSeamTolerance = 0.5e-3;
inline constexpr double kSeamReach = 0.01;

enum class SeamKind { kGap, kOverlap, kMisaligned };

struct SeamProblem {
  SeamKind kind = SeamKind::kGap;
  double distance = 0.0;  // the largest distance between the two edges along their seam, metres
  std::string edgeA;      // "bottom", "right", "top" or "left" (as the viewer sees it)
  std::string edgeB;
};

// The first edge pair of a and b that nearly shares an edge without sharing it.
std::optional<SeamProblem> edgeSeamProblem(const Screen& a, const Screen& b);

// The area (m^2) over which two coplanar screens overlap, when it is more than kSeamTolerance
// across; empty when they are not coplanar or do not overlap that much.
std::optional<double> coplanarOverlapArea(const Screen& a, const Screen& b);

// The pairs (i, j), i < j, of screens whose bounding boxes, each grown by kSeamReach, meet:
// every pair that edgeSeamProblem or coplanarOverlapArea can report is among them. Each pair
// once, ordered by j, then i (the order a comparison of all pairs in file order takes).
// Found with a hierarchical grid (each box in the cells of the level whose cell size matches
// its own), so the work grows with the screens and the pairs that are actually near each
// other, not with the square of the screen count.
std::vector<std::pair<size_t, size_t>> nearbyScreenPairs(const std::vector<Screen>& screens);

// "gap", "overlap", "misalignment".
const char* seamKindName(SeamKind kind);

}  // namespace sw::stereo
