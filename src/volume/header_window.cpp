#include "volume/header_window.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parse.h"

namespace sw::volume {

namespace {

// The contract's normalisation of a value in the units of the loaded samples.
double normalizedValue(const Volume& volume, double value) {
  switch (volume.type()) {
    case SampleType::kUint8:
      return value / 255.0;
    case SampleType::kUint16:
      return value / 65535.0;
    case SampleType::kFloat32:
      break;
  }
  const double min = volume.rangeMin(), max = volume.rangeMax();
  return max > min ? (value - min) / (max - min) : 0.0;
}

}  // namespace

std::optional<WindowRange> headerWindowRange(const Volume& volume) {
  if (!volume.info.window) return std::nullopt;
  const VolumeWindow& w = *volume.info.window;
  const auto clamp = [](double v) { return std::clamp(v, 0.0, 1.0); };
  return WindowRange{clamp(normalizedValue(volume, w.center - w.width / 2)),
                     clamp(normalizedValue(volume, w.center + w.width / 2))};
}

std::string windowRampText(const WindowRange& range) {
  // Rounded to 6 digits so that the text stays short; equal ends make a step (a valid TF).
  const auto text = [](double v) { return shortestText(std::round(v * 1e6) / 1e6); };
  return text(range.low) + ":0:0:0:0," + text(range.high) + ":1:1:1:1";
}

TransferFunction headerWindowRamp(const Volume& volume) {
  const auto range = headerWindowRange(volume);
  if (!range) fail("--tf window", volume.info.source + "'s header gives no display window");
  return TransferFunction::parse(windowRampText(*range), "--tf window");
}

}  // namespace sw::volume
