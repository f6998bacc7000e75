#include "sw-volume/volume_summary.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sw::tools {

namespace {

int64_t rankOf(double fraction, int64_t count) {
  const auto rank = static_cast<int64_t>(std::ceil(fraction * static_cast<double>(count)));
  return std::clamp<int64_t>(rank, 1, count);
}

int binOf(double x, double min, double max) {
  if (!(max > min)) return 0;
  const auto bin = static_cast<int>((x - min) / (max - min) * kHistogramBins);
  return std::clamp(bin, 0, kHistogramBins - 1);
}

// uint8 and uint16: a count per value gives range, percentiles and histogram exactly.
template <class T>
void summarizeIntegers(const T* samples, int64_t n, SampleSummary& s) {
  std::vector<int64_t> counts(size_t{1} << (8 * sizeof(T)), 0);
  for (int64_t i = 0; i < n; ++i) ++counts[samples[i]];
  s.finite = n;
  int first = -1, last = -1;
  for (size_t v = 0; v < counts.size(); ++v)
    if (counts[v] > 0) {
      if (first < 0) first = static_cast<int>(v);
      last = static_cast<int>(v);
    }
  s.min = first;
  s.max = last;
  const int64_t ranks[3] = {rankOf(0.01, n), rankOf(0.5, n), rankOf(0.99, n)};
  double* outs[3] = {&s.p1, &s.p50, &s.p99};
  int64_t seen = 0;
  int next = 0;
  for (size_t v = 0; v < counts.size() && next < 3; ++v) {
    seen += counts[v];
    while (next < 3 && seen >= ranks[next]) *outs[next++] = static_cast<double>(v);
  }
  for (size_t v = 0; v < counts.size(); ++v)
    if (counts[v] > 0)
      s.histogram[static_cast<size_t>(binOf(static_cast<double>(v), s.min, s.max))] += counts[v];
}

void summarizeFloats(const float* samples, int64_t n, SampleSummary& s) {
  std::vector<float> finite;
  finite.reserve(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const float x = samples[i];
    if (std::isnan(x)) {
      ++s.nan;
    } else if (std::isinf(x)) {
      ++s.infinite;
    } else {
      finite.push_back(x);
    }
  }
  s.finite = static_cast<int64_t>(finite.size());
  if (finite.empty()) return;
  const auto [lo, hi] = std::minmax_element(finite.begin(), finite.end());
  s.min = static_cast<double>(*lo);
  s.max = static_cast<double>(*hi);
  for (const float x : finite)
    ++s.histogram[static_cast<size_t>(binOf(static_cast<double>(x), s.min, s.max))];
  const std::pair<double, double*> wanted[3] = {{0.01, &s.p1}, {0.5, &s.p50}, {0.99, &s.p99}};
  for (const auto& [fraction, out] : wanted) {
    const auto at = finite.begin() + (rankOf(fraction, s.finite) - 1);
    std::nth_element(finite.begin(), at, finite.end());
    *out = static_cast<double>(*at);
  }
}

}  // namespace

SampleSummary summarize(const volume::Volume& volume) {
  SampleSummary s;
  const int64_t n = volume.voxelCount();
  switch (volume.type()) {
    case volume::SampleType::kUint8:
      summarizeIntegers(volume.samples<uint8_t>(), n, s);
      break;
    case volume::SampleType::kUint16:
      summarizeIntegers(volume.samples<uint16_t>(), n, s);
      break;
    case volume::SampleType::kFloat32:
      summarizeFloats(volume.samples<float>(), n, s);
      break;
  }
  return s;
}

}  // namespace sw::tools
