// ShearWarpSeries: see shear_warp_series.h.

#include "sw-bench/shear_warp_series.h"

#include <cmath>

#include "bench_support.h"

namespace sw::bench {
namespace {

using sw::tools::median;
using sw::tools::medianOfDefined;
using sw::tools::ratioOrNull;

constexpr double kNsPerMs = 1e6;

}  // namespace

nlohmann::json jsonOrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

void ShearWarpSeries::add(const compositor::FrameResult& r) {
  mPlanMs.push_back(r.planMs);
  mCompositeMs.push_back(r.compositeMs);
  mWarpMs.push_back(r.warpMs);
  mFrameMs.push_back(r.planMs + r.compositeMs + r.warpMs);
  const compositor::CompositeStats& s = r.stats;
  mCounts.push_back({s.samples, s.pixelsVisited, s.runsVisited, s.sliceRows, s.bytesRead,
                     s.skippedOpaque, s.skippedByRle, r.warpedPixels});
}

const char* ShearWarpSeries::stageName(Stage stage) {
  switch (stage) {
    case Stage::kFrame:
      return "frame";
    case Stage::kComposite:
      return "composite";
    case Stage::kWarp:
      return "warp";
  }
  return "frame";
}

const std::vector<double>& ShearWarpSeries::stageMs(Stage stage) const {
  switch (stage) {
    case Stage::kComposite:
      return mCompositeMs;
    case Stage::kWarp:
      return mWarpMs;
    case Stage::kFrame:
      break;
  }
  return mFrameMs;
}

std::optional<double> ShearWarpSeries::warpShareMedian() const {
  std::vector<std::optional<double>> shares;
  for (size_t f = 0; f < mFrameMs.size(); ++f)
    shares.push_back(ratioOrNull(mWarpMs[f], mFrameMs[f]));
  return medianOfDefined(shares);
}

double ShearWarpSeries::frameMedianMs() const { return median(mFrameMs); }
double ShearWarpSeries::compositeMedianMs() const { return median(mCompositeMs); }

double ShearWarpSeries::samplesMedian() const {
  std::vector<double> samples;
  for (const Counts& c : mCounts) samples.push_back(static_cast<double>(c.samples));
  return median(samples);
}

nlohmann::json ShearWarpSeries::mediansJson() const {
  return {{"plan", median(mPlanMs)},
          {"composite", median(mCompositeMs)},
          {"warp", median(mWarpMs)},
          {"frame", median(mFrameMs)}};
}

nlohmann::json ShearWarpSeries::costModelJson() const {
  const auto perFrame = [&](const std::vector<double>& ms, int64_t Counts::*count) {
    std::vector<std::optional<double>> values;
    for (size_t f = 0; f < ms.size(); ++f)
      values.push_back(ratioOrNull(ms[f] * kNsPerMs, static_cast<double>(mCounts[f].*count)));
    return jsonOrNull(medianOfDefined(values));
  };
  const auto countMedian = [&](int64_t Counts::*count) {
    std::vector<double> values;
    for (const Counts& c : mCounts) values.push_back(static_cast<double>(c.*count));
    // A count stays an integer in the JSON unless an even frame count splits it.
    const double m = median(values);
    return std::floor(m) == m ? nlohmann::json(static_cast<int64_t>(m)) : nlohmann::json(m);
  };
  // Keys as sw-render's --stats names the same counters.
  return {{"composite_ns_per_sample", perFrame(mCompositeMs, &Counts::samples)},
          {"composite_ns_per_pixel_slice", perFrame(mCompositeMs, &Counts::pixelsVisited)},
          {"warp_ns_per_output_pixel", perFrame(mWarpMs, &Counts::warpedPixels)},
          {"samples_composited", countMedian(&Counts::samples)},
          {"pixel_slices_visited", countMedian(&Counts::pixelsVisited)},
          {"runs_visited", countMedian(&Counts::runsVisited)},
          {"slice_rows", countMedian(&Counts::sliceRows)},
          {"classified_bytes_read", countMedian(&Counts::bytesRead)},
          {"samples_skipped_opaque", countMedian(&Counts::skippedOpaque)},
          {"samples_skipped_rle", countMedian(&Counts::skippedByRle)},
          {"warped_pixels", countMedian(&Counts::warpedPixels)}};
}

}  // namespace sw::bench
