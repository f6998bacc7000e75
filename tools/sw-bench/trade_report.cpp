// What sw-bench trade writes: see trade_report.h.

#include "sw-bench/trade_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "bench_support.h"
#include "sw-bench/pareto_front.h"
#include "sw-bench/shear_warp_series.h"

namespace sw::bench {
namespace {

using Group = std::pair<std::string, std::string>;  // volume, view

std::map<Group, size_t> groupNumbers(const std::vector<TradeRow>& rows) {
  std::map<Group, size_t> groups;
  for (const TradeRow& r : rows) groups.emplace(Group{r.volume, r.view}, groups.size());
  return groups;
}

bool isDefaultShearWarp(const TradeRow& r) { return r.knobs == knobsJson({}); }

// "default", the knobs away from their defaults ("quality=2, interp=nearest"), or the peer.
std::string knobsText(const TradeRow& r) {
  if (r.knobs.value("renderer", "") != "shearwarp") return r.knobs.value("renderer", "peer");
  const nlohmann::json defaults = knobsJson({});
  std::string text;
  for (const auto& [name, value] : r.knobs.items()) {
    if (defaults.value(name, nlohmann::json()) == value) continue;
    text += (text.empty() ? "" : ", ") + name + "=" + value.get<std::string>();
  }
  return text.empty() ? "default" : text;
}

std::string numberText(const std::optional<double>& value, int decimals) {
  if (!value) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, *value);
  return buffer;
}

}  // namespace

std::vector<size_t> tradePareto(const std::vector<TradeRow>& rows) {
  const std::map<Group, size_t> groups = groupNumbers(rows);
  std::vector<TradePoint> points;
  for (const TradeRow& r : rows)
    points.push_back({groups.at({r.volume, r.view}), r.frameMs,
                      r.error.psnrMasked.value_or(std::numeric_limits<double>::quiet_NaN())});
  return paretoFront(points);
}

nlohmann::json tradeJson(const std::vector<TradeRow>& rows) {
  nlohmann::json settings = nlohmann::json::array();
  for (const TradeRow& r : rows)
    settings.push_back({{"volume", r.volume},
                        {"view", r.view},
                        {"knobs", r.knobs},
                        {"frame_ms", r.frameMs},
                        {"psnr", jsonOrNull(r.error.psnr)},
                        {"psnr_masked", jsonOrNull(r.error.psnrMasked)},
                        {"ssim", jsonOrNull(r.error.ssim)},
                        {"popping", jsonOrNull(r.error.popping)}});
  return {{"settings", settings}, {"pareto", tradePareto(rows)}};
}

std::string tradeMarkdown(const std::vector<TradeRow>& rows,
                          const std::vector<std::string>& notes) {
  std::map<Group, double> defaultMs;
  for (const TradeRow& r : rows)
    if (isDefaultShearWarp(r)) defaultMs.emplace(Group{r.volume, r.view}, r.frameMs);
  const std::vector<size_t> pareto = tradePareto(rows);
  std::string md =
      "| volume | view | setting | frame ms | x default | PSNR dB | masked PSNR dB | SSIM | "
      "popping | Pareto |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const TradeRow& r = rows[i];
    const auto base = defaultMs.find({r.volume, r.view});
    const std::optional<double> ratio =
        base == defaultMs.end() ? std::nullopt : sw::tools::ratioOrNull(r.frameMs, base->second);
    md += "| " + r.volume + " | " + r.view + " | " + knobsText(r) + " | " +
          numberText(r.frameMs, 2) + " | " + numberText(ratio, 2) + " | " +
          numberText(r.error.psnr, 1) + " | " + numberText(r.error.psnrMasked, 1) + " | " +
          numberText(r.error.ssim, 4) + " | " + numberText(r.error.popping, 3) + " | " +
          (std::binary_search(pareto.begin(), pareto.end(), i) ? "yes" : "") + " |\n";
  }
  for (const std::string& note : notes) md += "\nSkipped: " + note + "\n";
  return md;
}

}  // namespace sw::bench
