#include "sw-volume/info_report.h"

#include <algorithm>
#include <cstdio>
#include <glm/matrix.hpp>

#include "volume/header_window.h"
#include "volume/memory_budget.h"

namespace sw::tools {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string orientationOf(const volume::Volume& v) {
  return v.info.orientation.empty() ? "voxel axes (the header gives no orientation)"
                                    : v.info.orientation;
}

// The header's voxel-to-RAS map (docs/orientation.md), or why there is none.
std::string rasText(const volume::Volume& v) {
  return v.info.rasFromVoxel ? volume::rasFromVoxelText(*v.info.rasFromVoxel)
                             : "none (the header gives no anatomical orientation; "
                               "--orientation header refuses this volume)";
}

nlohmann::json rasJson(const volume::Volume& v) {
  if (!v.info.rasFromVoxel) return nullptr;
  const volume::RasFromVoxel& m = *v.info.rasFromVoxel;
  nlohmann::json axes = nlohmann::json::array();
  for (int a = 0; a < 3; ++a) axes.push_back({m.axes[a].x, m.axes[a].y, m.axes[a].z});
  return {{"axes_mm", axes},
          {"origin_mm", {m.originRas.x, m.originRas.y, m.originRas.z}},
          {"axis_codes", volume::axisCodes(m)},
          {"mirrored", glm::determinant(m.axes) < 0.0}};
}

// One line per bin: its range, its count and a bar scaled to the fullest bin.
std::string histogramText(const SampleSummary& s) {
  constexpr int kBarChars = 40;
  const int64_t fullest = *std::max_element(s.histogram.begin(), s.histogram.end());
  const double width = (s.max - s.min) / kHistogramBins;
  std::string text;
  for (int b = 0; b < kHistogramBins; ++b) {
    const int64_t count = s.histogram[static_cast<size_t>(b)];
    const auto bar = fullest > 0 ? static_cast<int>(count * kBarChars / fullest) : 0;
    char line[160];
    std::snprintf(line, sizeof line, "  [%12s, %12s%c %12lld %s\n",
                  number(s.min + b * width).c_str(), number(s.min + (b + 1) * width).c_str(),
                  b + 1 == kHistogramBins ? ']' : ')', static_cast<long long>(count),
                  std::string(static_cast<size_t>(bar), '#').c_str());
    text += line;
  }
  return text;
}

std::string memoryText(const VolumeReport& r) {
  const ClassifiedSize& c = r.classified;
  return "memory: " + volume::bytesText(r.loadedBytes) + " loaded (budget " +
         volume::bytesText(r.budgetBytes) + "); classified for the TF '" + r.transferFunction +
         "': " + volume::bytesText(c.total()) + " with all three axes (x " +
         volume::bytesText(c.perAxis[0]) + ", y " + volume::bytesText(c.perAxis[1]) + ", z " +
         volume::bytesText(c.perAxis[2]) + ", table " + volume::bytesText(c.tableBytes) + ")\n";
}

// The header's display window, in sample units and as the TF that ramps over it
// (docs/dicom.md, "Window"); empty when the header gives none.
std::string windowText(const volume::Volume& v) {
  const auto range = volume::headerWindowRange(v);
  if (!range) return {};
  return "window: center " + number(v.info.window->center) + ", width " +
         number(v.info.window->width) + " (from the header): v " + number(range->low) + " to " +
         number(range->high) + ", as a TF: --tf " + volume::windowRampText(*range) + "\n";
}

nlohmann::json windowJson(const volume::Volume& v) {
  const auto range = volume::headerWindowRange(v);
  if (!range) return nullptr;
  return {{"center", v.info.window->center},
          {"width", v.info.window->width},
          {"v", {range->low, range->high}},
          {"tf", volume::windowRampText(*range)}};
}

}  // namespace

std::string reportText(const VolumeReport& r) {
  const volume::Volume& v = *r.volume;
  const auto& d = v.dims();
  const auto& sp = v.spacing();
  const auto e = v.extent();
  const SampleSummary& s = r.samples;
  std::string text = "volume: " + v.info.source + " (" + v.info.format + ")\n";
  text +=
      "dimensions: " + volume::dimsText(d) + " (" + std::to_string(v.voxelCount()) + " samples)\n";
  text += std::string("type: ") + volume::sampleTypeName(v.type()) + "\n";
  text += "spacing: " + number(sp.x) + " " + number(sp.y) + " " + number(sp.z) + " (extent " +
          number(e.x) + " " + number(e.y) + " " + number(e.z) + ")\n";
  text += "timepoints: " + std::to_string(r.timepoints) + " (this is timepoint " +
          std::to_string(r.timepoint) + ")\n";
  text += "orientation: " + orientationOf(v) + "\n";
  text += "voxel to RAS: " + rasText(v) + "\n";
  if (!v.info.note.empty()) text += "note: " + v.info.note + "\n";
  text += windowText(v);
  text += "range: " + number(s.min) + " to " + number(s.max) + " over " + std::to_string(s.finite) +
          " finite samples (" + std::to_string(s.nan) + " NaN, " + std::to_string(s.infinite) +
          " infinite)\n";
  text += "percentiles: 1% " + number(s.p1) + ", 50% " + number(s.p50) + ", 99% " + number(s.p99) +
          "\n";
  text += "histogram (" + std::to_string(kHistogramBins) + " bins over the range):\n" +
          histogramText(s);
  return text + memoryText(r);
}

nlohmann::json reportJson(const VolumeReport& r) {
  const volume::Volume& v = *r.volume;
  const auto& d = v.dims();
  const auto& sp = v.spacing();
  const SampleSummary& s = r.samples;
  const ClassifiedSize& c = r.classified;
  return {{"source", v.info.source},
          {"format", v.info.format},
          {"dims", {d.x, d.y, d.z}},
          {"type", volume::sampleTypeName(v.type())},
          {"spacing", {sp.x, sp.y, sp.z}},
          {"timepoints", r.timepoints},
          {"timepoint", r.timepoint},
          {"orientation", v.info.orientation.empty() ? nlohmann::json("voxel axes")
                                                     : nlohmann::json(v.info.orientation)},
          {"ras_from_voxel", rasJson(v)},
          {"note", v.info.note},
          {"window", windowJson(v)},
          {"range", {s.min, s.max}},
          {"finite_samples", s.finite},
          {"nan_samples", s.nan},
          {"inf_samples", s.infinite},
          {"percentiles", {{"1", s.p1}, {"50", s.p50}, {"99", s.p99}}},
          {"histogram", s.histogram},
          {"memory",
           {{"loaded_bytes", r.loadedBytes},
            {"budget_bytes", r.budgetBytes},
            {"transfer_function", r.transferFunction},
            {"classified_bytes_per_axis", c.perAxis},
            {"classified_table_bytes", c.tableBytes},
            {"classified_bytes", c.total()}}}};
}

}  // namespace sw::tools
