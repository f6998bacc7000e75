#pragma once
// What every benchmark and frame loop in tools/ reports the same way: medians of per-frame
// times, and the paper's benchmark path (Schulze & Lang, section 5: the camera circling the
// volume about the vertical axis in 2-degree steps, looking at its centre).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "core/camera_spec.h"

namespace sw::tools {

// The median (mean of the two middle values for an even count); 0 for no values.
inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Frame `frame` of the rotation: the eye `distance` world units from the centre, `stepDeg`
// further round per frame, perspective with the given field of view.
inline CameraSpec rotationCamera(int frame, double stepDeg, double distance, double fovyDeg) {
  CameraSpec camera;
  const double a = frame * stepDeg * std::numbers::pi / 180.0;
  camera.eye = {distance * std::sin(a), 0.0, distance * std::cos(a)};
  camera.fovyDeg = fovyDeg;
  return camera;
}

// numerator / denominator, or nullopt when the denominator is not a positive finite number
// (a statistic nobody has filled in yet reads 0; a ratio over it means nothing). Reported as
// JSON null, never as infinity.
inline std::optional<double> ratioOrNull(double numerator, double denominator) {
  if (!(denominator > 0.0) || !std::isfinite(denominator) || !std::isfinite(numerator))
    return std::nullopt;
  return numerator / denominator;
}

// The median of the values that exist; nullopt when none does.
inline std::optional<double> medianOfDefined(const std::vector<std::optional<double>>& values) {
  std::vector<double> defined;
  for (const std::optional<double>& v : values) {
    if (v) defined.push_back(*v);
  }
  if (defined.empty()) return std::nullopt;
  return median(std::move(defined));
}

}  // namespace sw::tools
