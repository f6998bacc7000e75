#pragma once
// What sw-bench trade writes (docs/speed-vs-accuracy.md, "output"): the JSON
//   {"settings": [{"volume", "view", "knobs": {...}, "frame_ms", "psnr", "psnr_masked",
//                  "ssim", "popping"}, ...], "pareto": [indices into settings]}
// (an undefined or infinite number is null), and the same rows as a markdown table with each
// row's time as a ratio to its group's default shear-warp setting. The Pareto front is taken
// per volume and view (pareto_front.h) on frame_ms against psnr_masked.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sw-bench/trade_run.h"

namespace sw::bench {

std::vector<size_t> tradePareto(const std::vector<TradeRow>& rows);
nlohmann::json tradeJson(const std::vector<TradeRow>& rows);
std::string tradeMarkdown(const std::vector<TradeRow>& rows, const std::vector<std::string>& notes);

}  // namespace sw::bench
