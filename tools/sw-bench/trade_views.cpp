// The trade views: see trade_views.h.

#include "sw-bench/trade_views.h"

#include <algorithm>
#include <cmath>

#include "bench_support.h"
#include "core/error.h"

namespace sw::bench {
namespace {

constexpr double kOffAxisDeg = 20.0;  // see trade_views.h: the views that start off the axis

}  // namespace

int TradeView::firstFrame(double stepDeg) const {
  return static_cast<int>(std::lround(startDeg / stepDeg));
}

CameraSpec TradeView::camera(int frame, double stepDeg) const {
  CameraSpec c = sw::tools::rotationCamera(firstFrame(stepDeg) + frame, stepDeg, distance, fovyDeg);
  if (parallel) {
    c.projection = Projection::kParallel;
    c.orthoHeight = orthoHeight;
  }
  return c;
}

std::vector<TradeView> tradeViews(const volume::Volume& volume) {
  // The contract's placement: physical extent over its longest edge, centred at the origin.
  const volume::Dims& n = volume.dims();
  const glm::dvec3 extent =
      glm::dvec3(static_cast<double>(n.x), static_cast<double>(n.y), static_cast<double>(n.z)) *
      volume.spacing();
  const double halfZ = 0.5 * extent.z / std::max({extent.x, extent.y, extent.z});
  return {{"far", 2.8, 30.0, false, 1.5, kOffAxisDeg},
          {"near", halfZ + 0.05, 60.0},
          {"inside", 0.5 * halfZ, 90.0},
          {"wide", 1.2, 100.0, false, 1.5, kOffAxisDeg}};
}

TradeView parallelTradeView() { return {"parallel", 2.8, 30.0, true, 1.5, kOffAxisDeg}; }

std::vector<TradeView> tradeViewsNamed(const volume::Volume& volume,
                                       const std::vector<std::string>& names) {
  const std::vector<TradeView> all = tradeViews(volume);
  std::vector<TradeView> chosen;
  for (const std::string& name : names) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const TradeView& v) { return v.name == name; });
    if (it == all.end()) fail("--views", "no view '" + name + "' (far, near, inside, wide)");
    chosen.push_back(*it);
  }
  return chosen;
}

}  // namespace sw::bench
