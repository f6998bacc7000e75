#pragma once
// Reading sw-display's --stats (tools/sw-display/main.cpp, writeRunStats) for sw-bench
// paper: per frame, the slowest fresh pipe's value of a stage, as tools/sw-stereo-bench.sh
// reads it, and the median of that over the run.

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.h"

namespace sw::bench {

inline double slowestPipeMedian(const nlohmann::json& stats, const std::string& key) {
  std::vector<double> perFrame;
  for (const nlohmann::json& frame : stats.at("per_frame")) {
    double slowest = 0.0;
    for (const nlohmann::json& pipe : frame.at("pipes"))
      if (pipe.at("status") == "fresh") slowest = std::max(slowest, pipe.at(key).get<double>());
    perFrame.push_back(slowest);
  }
  return sw::tools::median(perFrame);
}

}  // namespace sw::bench
