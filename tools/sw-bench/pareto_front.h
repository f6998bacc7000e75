#pragma once
// The Pareto front of sw-bench trade (docs/speed-vs-accuracy.md, "the Pareto front"): the
// settings no other setting beats on both counts, faster-or-equal and at-least-as-accurate,
// and strictly better on one. Computed per group (one volume and view: settings of different
// volumes or views are not alternatives to each other) by sorting on time and keeping each
// point more accurate than every faster one, O(n log n); the test holds it to the definition
// checked pair by pair.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <vector>

namespace sw::bench {

struct TradePoint {
  size_t group = 0;    // points are compared only within their group
  double ms = 0.0;     // lower is better
  double score = 0.0;  // higher is better (masked PSNR in dB); NaN: never on the front
};

// Indices of the points on their group's front, ascending. Points with equal time and score
// are all kept (neither beats the other).
inline std::vector<size_t> paretoFront(const std::vector<TradePoint>& points) {
  // NaN sorts as the worst score, so the order stays a strict weak one.
  const auto score = [&](size_t i) {
    const double s = points[i].score;
    return std::isnan(s) ? -std::numeric_limits<double>::infinity() : s;
  };
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const TradePoint &p = points[a], &q = points[b];
    if (p.group != q.group) return p.group < q.group;
    if (p.ms != q.ms) return p.ms < q.ms;
    return score(a) > score(b);  // among equal times the most accurate first
  });
  std::vector<size_t> front;
  size_t i = 0;
  while (i < order.size()) {
    const size_t group = points[order[i]].group;
    double best = -std::numeric_limits<double>::infinity();  // best score of faster points
    while (i < order.size() && points[order[i]].group == group) {
      // Points of one time: each is beaten by any faster point at least as accurate, or by an
      // equally fast one that is more accurate (the first of the run, sorted by score).
      size_t end = i;
      while (end < order.size() && points[order[end]].group == group &&
             points[order[end]].ms == points[order[i]].ms)
        ++end;
      const double top = score(order[i]);
      for (size_t k = i; k < end; ++k) {
        if (!std::isnan(points[order[k]].score) && score(order[k]) > best && score(order[k]) == top)
          front.push_back(order[k]);
      }
      best = std::max(best, top);
      i = end;
    }
  }
  std::sort(front.begin(), front.end());
  return front;
}

}  // namespace sw::bench
