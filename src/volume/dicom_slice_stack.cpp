#include "volume/dicom_slice_stack.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numeric>

#include "core/check.h"
#include "core/error.h"
#include "core/parse.h"
#include "volume/sample_reader.h"

namespace sw::volume {

namespace {

constexpr double kMinToleranceMm = 1e-3;

std::string mm(double value) { return shortestText(std::round(value * 1e4) / 1e4) + " mm"; }

std::string pointText(const glm::dvec3& p) {
  return "(" + shortestText(p.x) + ", " + shortestText(p.y) + ", " + shortestText(p.z) + ")";
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// One consecutive pair of the sorted slices and what lies between them.
struct Step {
  const std::string& from;
  const std::string& to;
  glm::dvec3 start;
  glm::dvec3 delta;
  double gap;  // delta along the normal
};

void checkStep(const Step& s, const glm::dvec3& normal, double spacing, const std::string& where) {
  const std::string pair = baseName(s.from) + " and " + baseName(s.to);
  if (s.gap < kMinToleranceMm)
    fail(where, "two slices at the same position " + pointText(s.start) + ": " + pair +
                    " (a duplicate, or two series with one Series Instance UID)");
  const double tolerance = std::max(kMinToleranceMm, kSliceGapTolerance * spacing);
  const double across = glm::length(s.delta - s.gap * normal);
  if (across > tolerance)
    fail(where, "slices are sheared: from " + pair + " the position moves " + mm(across) +
                    " across the slice normal (gantry tilt); only stacks along the normal are "
                    "read");
  if (std::abs(s.gap - spacing) <= tolerance) return;
  const double multiple = std::round(s.gap / spacing);
  if (multiple >= 2 && std::abs(s.gap - multiple * spacing) <= multiple * tolerance)
    fail(where, "missing slice: " + shortestText(multiple - 1) + " slice(s) missing between " +
                    pair + " (" + mm(s.gap) + " apart, " + mm(spacing) + " elsewhere)");
  fail(where, "uneven slice spacing: " + pair + " are " + mm(s.gap) + " apart, " + mm(spacing) +
                  " elsewhere (only evenly spaced series are read)");
}

}  // namespace

SliceStack stackSlices(const std::vector<glm::dvec3>& positions,
                       const std::vector<std::string>& paths, const glm::dvec3& normal,
                       const std::string& where) {
  SW_CHECK_EQ(positions.size(), paths.size());
  SliceStack stack;
  stack.order.resize(positions.size());
  std::iota(stack.order.begin(), stack.order.end(), size_t{0});
  std::vector<double> along(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) along[i] = glm::dot(positions[i], normal);
  // Ties (duplicates, refused below) by path, so that the message does not depend on the
  // order the folder lists its files in.
  std::sort(stack.order.begin(), stack.order.end(), [&](size_t a, size_t b) {
    return along[a] != along[b] ? along[a] < along[b] : paths[a] < paths[b];
  });
  if (positions.size() < 2) return stack;
  std::vector<double> gaps;
  for (size_t k = 0; k + 1 < stack.order.size(); ++k)
    gaps.push_back(along[stack.order[k + 1]] - along[stack.order[k]]);
  const double spacing = median(gaps);
  for (size_t k = 0; k + 1 < stack.order.size(); ++k) {
    const size_t a = stack.order[k], b = stack.order[k + 1];
    checkStep({paths[a], paths[b], positions[a], positions[b] - positions[a], gaps[k]}, normal,
              spacing, where);
  }
  // Every gap is the spacing within tolerance: their mean is the best estimate of it.
  stack.spacing =
      (along[stack.order.back()] - along[stack.order.front()]) / static_cast<double>(gaps.size());
  return stack;
}

}  // namespace sw::volume
