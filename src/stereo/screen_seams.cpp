#include "stereo/screen_seams.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <limits>
#include <unordered_map>
#include <vector>

namespace sw::stereo {

const char* seamKindName(SeamKind kind) {
  switch (kind) {
    case SeamKind::kGap:
      return "gap";
    case SeamKind::kOverlap:
      return "overlap";
    case SeamKind::kMisaligned:
      return "misalignment";
  }
  return "unknown";
}

namespace {
struct Edge {
  const char* name;
  glm::dvec3 from;
  glm::dvec3 to;
  glm::dvec3 inward;  // unit, in the screen's plane, perpendicular to the edge, into the screen
};

void edgesOf(const Screen& s, Edge (&edges)[4]) {
  const glm::dvec3 right = s.rightRoom();
  const glm::dvec3 up = s.upRoom();
  const glm::dvec3 ur = s.upperRightRoom();
  edges[0] = {"bottom", s.lowerLeftRoom, s.lowerRightRoom, up};
  edges[1] = {"right", s.lowerRightRoom, ur, -right};
  edges[2] = {"top", ur, s.upperLeftRoom, -up};
  edges[3] = {"left", s.upperLeftRoom, s.lowerLeftRoom, right};
}

std::optional<SeamProblem> edgePairProblem(const Edge& a, const Edge& b) {
  const glm::dvec3 along = a.to - a.from;
  const double length = glm::length(along);
  if (!(length > 0.0)) return std::nullopt;
  const glm::dvec3 t = along / length;
  const double s0 = glm::dot(b.from - a.from, t);
  const double s1 = glm::dot(b.to - a.from, t);
  const double low = std::max(0.0, std::min(s0, s1));
  const double high = std::min(length, std::max(s0, s1));
  if (!(high - low > kSeamReach)) return std::nullopt;
  // B's edge at the ends of the stretch they share, relative to A's edge there; the offset
  // is affine along the stretch, so its largest length is at an end.
  auto offsetAt = [&](double s) {
    const glm::dvec3 onB = b.from + ((s - s0) / (s1 - s0)) * (b.to - b.from);
    return onB - (a.from + s * t);
  };
  const glm::dvec3 offsetLow = offsetAt(low);
  const glm::dvec3 offsetHigh = offsetAt(high);
  const double distance = std::max(glm::length(offsetLow), glm::length(offsetHigh));
  if (distance > kSeamReach || distance <= kSeamTolerance) return std::nullopt;
  const glm::dvec3 offset = 0.5 * (offsetLow + offsetHigh);
  // B moved into itself (or A out of itself) opens a gap; the other way they overlap.
  const double opening = glm::dot(offset, b.inward) - glm::dot(offset, a.inward);
  SeamProblem problem;
  problem.distance = distance;
  problem.edgeA = a.name;
  problem.edgeB = b.name;
  if (opening > kSeamTolerance)
    problem.kind = SeamKind::kGap;
  else if (opening < -kSeamTolerance)
    problem.kind = SeamKind::kOverlap;
  else
    problem.kind = SeamKind::kMisaligned;
  return problem;
}

using Polygon = std::vector<glm::dvec2>;

// Sutherland-Hodgman: the part of a convex polygon where coordinate `axis` is >= bound
// (sign +1) or <= bound (sign -1).
Polygon clipHalfPlane(const Polygon& polygon, int axis, double bound, double sign) {
  Polygon out;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& p = polygon[i];
    const glm::dvec2& q = polygon[(i + 1) % n];
    const double dp = sign * (p[axis] - bound);
    const double dq = sign * (q[axis] - bound);
    if (dp >= 0.0) out.push_back(p);
    if ((dp >= 0.0) != (dq >= 0.0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

double polygonArea(const Polygon& polygon) {
  double twice = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2& p = polygon[i];
    const glm::dvec2& q = polygon[(i + 1) % polygon.size()];
    twice += p.x * q.y - q.x * p.y;
  }
  return 0.5 * std::abs(twice);
}

Polygon clipToRectangle(Polygon polygon, double x0, double x1, double y0, double y1) {
  polygon = clipHalfPlane(polygon, 0, x0, 1.0);
  polygon = clipHalfPlane(polygon, 0, x1, -1.0);
  polygon = clipHalfPlane(polygon, 1, y0, 1.0);
  return clipHalfPlane(polygon, 1, y1, -1.0);
}
}  // namespace

namespace {
struct Box {
  glm::dvec3 low;
  glm::dvec3 high;
  int level = 0;
};

struct CellKey {
  int level;
  int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.level) * 0x9e3779b97f4a7c15ull;
    for (const int64_t v : {k.x, k.y, k.z}) {
      h ^= static_cast<uint64_t>(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return static_cast<size_t>(h);
  }
};

// The smallest cells: 4 * kSeamReach, twice the smallest grown box (a 1 cm screen grown by
// 1 cm on each side is 3 cm across).
constexpr double kBaseCell = 4.0 * kSeamReach;
constexpr int kMaxLevel = 40;

double cellSize(int level) { return std::ldexp(kBaseCell, level); }

// The cell index of coordinate x, clamped far beyond any room (coordinates are checked to
// lie within 1 km) so that the conversion is always defined.
int64_t cellIndex(double x, int level) {
  const double index = std::floor(x / cellSize(level));
  return static_cast<int64_t>(std::clamp(index, -1e15, 1e15));
}

Box boxOf(const Screen& s) {
  const glm::dvec3 corners[4] = {s.lowerLeftRoom, s.lowerRightRoom, s.upperRightRoom(),
                                 s.upperLeftRoom};
  Box box{corners[0], corners[0], 0};
  for (const glm::dvec3& c : corners) {
    box.low = glm::min(box.low, c);
    box.high = glm::max(box.high, c);
  }
  box.low -= glm::dvec3(kSeamReach);
  box.high += glm::dvec3(kSeamReach);
  const glm::dvec3 size = box.high - box.low;
  const double extent = std::max({size.x, size.y, size.z});
  while (box.level < kMaxLevel && !(cellSize(box.level) >= extent)) ++box.level;
  return box;
}

bool boxesMeet(const Box& a, const Box& b) {
  return a.low.x <= b.high.x && b.low.x <= a.high.x && a.low.y <= b.high.y && b.low.y <= a.high.y &&
         a.low.z <= b.high.z && b.low.z <= a.high.z;
}

// Calls f(key) for each cell of `level` that the box overlaps (at most 8 at the box's own
// level or above, the only levels asked for).
template <class F>
void forCells(const Box& box, int level, F&& f) {
  const int64_t x0 = cellIndex(box.low.x, level), x1 = cellIndex(box.high.x, level);
  const int64_t y0 = cellIndex(box.low.y, level), y1 = cellIndex(box.high.y, level);
  const int64_t z0 = cellIndex(box.low.z, level), z1 = cellIndex(box.high.z, level);
  for (int64_t x = x0; x <= x1; ++x)
    for (int64_t y = y0; y <= y1; ++y)
      for (int64_t z = z0; z <= z1; ++z) f(CellKey{level, x, y, z});
}
}  // namespace

std::vector<std::pair<size_t, size_t>> nearbyScreenPairs(const std::vector<Screen>& screens) {
  std::vector<Box> boxes;
  boxes.reserve(screens.size());
  int topLevel = 0;
  for (const Screen& screen : screens) {
    boxes.push_back(boxOf(screen));
    topLevel = std::max(topLevel, boxes.back().level);
  }
  std::unordered_map<CellKey, std::vector<size_t>, CellHash> cells;
  for (size_t i = 0; i < boxes.size(); ++i)
    forCells(boxes[i], boxes[i].level, [&](const CellKey& key) { cells[key].push_back(i); });
  std::vector<std::pair<size_t, size_t>> pairs;  // (j, i), j > i, while collecting
  for (size_t j = 0; j < boxes.size(); ++j) {
    // Boxes of a lower level find this one from their side.
    for (int level = boxes[j].level; level <= topLevel; ++level)
      forCells(boxes[j], level, [&](const CellKey& key) {
        const auto found = cells.find(key);
        if (found == cells.end()) return;
        for (const size_t i : found->second)
          if (i != j && boxesMeet(boxes[i], boxes[j]))
            pairs.emplace_back(std::max(i, j), std::min(i, j));
      });
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (auto& [a, b] : pairs) std::swap(a, b);
  return pairs;
}

std::optional<SeamProblem> edgeSeamProblem(const Screen& a, const Screen& b) {
  Edge edgesA[4];
  Edge edgesB[4];
  edgesOf(a, edgesA);
  edgesOf(b, edgesB);
  for (const Edge& edgeA : edgesA)
    for (const Edge& edgeB : edgesB)
      if (auto problem = edgePairProblem(edgeA, edgeB)) return problem;
  return std::nullopt;
}

std::optional<double> coplanarOverlapArea(const Screen& a, const Screen& b) {
  const glm::dvec3 normal = a.normalRoom();
  if (!(std::abs(glm::dot(normal, b.normalRoom())) >= 1.0 - 1e-9)) return std::nullopt;
  const glm::dvec3 cornersB[4] = {b.lowerLeftRoom, b.lowerRightRoom, b.upperRightRoom(),
                                  b.upperLeftRoom};
  for (const glm::dvec3& corner : cornersB)
    if (!(std::abs(signedDistanceToPlane(a, corner)) <= kSeamTolerance)) return std::nullopt;
  const glm::dvec3 right = a.rightRoom();
  const glm::dvec3 up = a.upRoom();
  Polygon quadB;
  for (const glm::dvec3& corner : cornersB) {
    const glm::dvec3 rel = corner - a.lowerLeftRoom;
    quadB.emplace_back(glm::dot(rel, right), glm::dot(rel, up));
  }
  const double width = a.width();
  const double height = a.height();
  const double m = kSeamTolerance;
  if (width <= 2.0 * m || height <= 2.0 * m) return std::nullopt;
  // Only overlap reaching more than the tolerance into A counts: clip against A shrunk by it.
  if (!(polygonArea(clipToRectangle(quadB, m, width - m, m, height - m)) > 0.0))
    return std::nullopt;
  return polygonArea(clipToRectangle(quadB, 0.0, width, 0.0, height));
}

}  // namespace sw::stereo
