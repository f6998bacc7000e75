// ThreadScaling: see thread_scaling.h.

#include "sw-bench/thread_scaling.h"

#include <algorithm>
#include <string>

#include "bench_support.h"

namespace sw::bench {

std::optional<double> pairedSpeedup(const std::vector<double>& base,
                                    const std::vector<double>& scaled) {
  std::vector<std::optional<double>> ratios;
  const size_t frames = std::min(base.size(), scaled.size());
  for (size_t f = 0; f < frames; ++f) ratios.push_back(sw::tools::ratioOrNull(base[f], scaled[f]));
  return sw::tools::medianOfDefined(ratios);
}

nlohmann::json threadScalingJson(const ThreadScaling& scaling, int threadsUsed,
                                 const ShearWarpSeries& basePerspective,
                                 const ShearWarpSeries& baseParallel) {
  nlohmann::json j = {{"threads", scaling.settings.threads},
                      {"threads_used", threadsUsed},
                      {"images_identical", scaling.imagesIdentical},
                      {"perspective_median_ms", scaling.perspective.mediansJson()},
                      {"parallel_median_ms", scaling.parallel.mediansJson()}};
  const struct {
    const char* name;
    const ShearWarpSeries& base;
    const ShearWarpSeries& scaled;
  } projections[] = {{"perspective", basePerspective, scaling.perspective},
                     {"parallel", baseParallel, scaling.parallel}};
  for (const auto& p : projections) {
    for (const ShearWarpSeries::Stage stage :
         {ShearWarpSeries::Stage::kFrame, ShearWarpSeries::Stage::kComposite,
          ShearWarpSeries::Stage::kWarp}) {
      const std::string key =
          std::string("speedup_") + p.name + "_" + ShearWarpSeries::stageName(stage);
      const std::vector<double>& base = p.base.stageMs(stage);
      const std::vector<double>& scaled = p.scaled.stageMs(stage);
      j[key] = jsonOrNull(pairedSpeedup(base, scaled));
      j[key + "_of_medians"] =
          jsonOrNull(sw::tools::ratioOrNull(sw::tools::median(base), sw::tools::median(scaled)));
    }
  }
  return j;
}

}  // namespace sw::bench
