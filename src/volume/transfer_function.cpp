#include "volume/transfer_function.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parse.h"
#include "core/text_file.h"

namespace sw::volume {

namespace {

constexpr size_t kMaxPoints = 65536;
constexpr size_t kMaxFileBytes = size_t{4} << 20;

TfPoint parsePoint(std::string_view text, const std::string& where) {
  const auto fields = split(text, ':');
  if (fields.size() != 5)
    fail(where,
         "a control point is v:r:g:b:a (five numbers), got '" + printableExcerpt(text, 80) + "'");
  double values[5];
  for (size_t i = 0; i < 5; ++i) values[i] = parseDouble(fields[i], where);
  return {values[0], values[1], values[2], values[3], values[4]};
}

}  // namespace

TransferFunction::TransferFunction(std::vector<TfPoint> points, const std::string& where)
    : mPoints(std::move(points)) {
  if (mPoints.empty()) fail(where, "a transfer function needs at least one control point");
  if (mPoints.size() > kMaxPoints)
    fail(where, "more than " + std::to_string(kMaxPoints) + " control points");
  for (size_t i = 0; i < mPoints.size(); ++i) {
    const TfPoint& p = mPoints[i];
    const std::string which = "control point " + std::to_string(i + 1);
    for (double x : {p.v, p.r, p.g, p.b, p.a})
      if (!(x >= 0.0 && x <= 1.0)) fail(where, which + ": every value must lie in [0, 1]");
    if (i > 0 && p.v < mPoints[i - 1].v)
      fail(where, which + ": v must not decrease (control points are sorted by v)");
    if (i > 1 && p.v == mPoints[i - 2].v)
      fail(where, which + ": at most two control points may share one v (a step)");
  }
}

TransferFunction TransferFunction::ramp() {
  return TransferFunction({{0, 0, 0, 0, 0}, {1, 1, 1, 1, 1}});
}

TransferFunction TransferFunction::parse(std::string_view spec, const std::string& where) {
  const std::string_view trimmed = trim(spec);
  if (trimmed == "ramp") return ramp();
  std::vector<TfPoint> points;
  for (std::string_view part : split(trimmed, ',')) points.push_back(parsePoint(part, where));
  return TransferFunction(std::move(points), where);
}

TransferFunction TransferFunction::fromFile(const std::string& path) {
  const std::string text = readTextFile(path, kMaxFileBytes, "the transfer function file");
  std::vector<TfPoint> points;
  size_t lineNumber = 0;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = std::string_view(text).substr(start, end - start);
    start = end + 1;
    ++lineNumber;
    std::string_view content = line;
    if (const size_t hash = content.find('#'); hash != std::string_view::npos)
      content = content.substr(0, hash);
    content = trim(content);
    if (content.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineNumber);
    if (content == "ramp") {
      points.insert(points.end(), {{0, 0, 0, 0, 0}, {1, 1, 1, 1, 1}});
      continue;
    }
    points.push_back(parsePoint(content, where));
  }
  if (points.empty()) fail(path, "no control points (expected lines v:r:g:b:a)");
  return TransferFunction(std::move(points), path);
}

glm::dvec4 TransferFunction::evaluate(double v) const {
  if (std::isnan(v)) return glm::dvec4(0.0);
  v = std::clamp(v, 0.0, 1.0);
  const auto rgba = [](const TfPoint& p) { return glm::dvec4(p.r, p.g, p.b, p.a); };
  if (v < mPoints.front().v) return rgba(mPoints.front());
  if (v >= mPoints.back().v) return rgba(mPoints.back());
  // First point with p.v > v; its predecessor has p.v <= v (the right side of any step).
  const auto upper = std::upper_bound(mPoints.begin(), mPoints.end(), v,
                                      [](double x, const TfPoint& p) { return x < p.v; });
  const TfPoint& hi = *upper;
  const TfPoint& lo = *(upper - 1);
  const double t = (v - lo.v) / (hi.v - lo.v);
  return rgba(lo) + t * (rgba(hi) - rgba(lo));
}

std::vector<glm::vec4> TransferFunction::sampleTable(size_t count) const {
  std::vector<glm::vec4> table(count);
  for (size_t i = 0; i < count; ++i) {
    const double v = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    table[i] = glm::vec4(evaluate(v));
  }
  return table;
}

bool TransferFunction::fullyTransparent() const {
  return std::all_of(mPoints.begin(), mPoints.end(), [](const TfPoint& p) { return p.a == 0.0; });
}

std::string TransferFunction::text() const {
  // Shortest round-trip form of each number, so the text parses back to the same function.
  std::string out;
  for (size_t i = 0; i < mPoints.size(); ++i) {
    const TfPoint& p = mPoints[i];
    const double values[5] = {p.v, p.r, p.g, p.b, p.a};
    for (int c = 0; c < 5; ++c) out += (c == 0 ? (i ? "," : "") : ":") + shortestText(values[c]);
  }
  return out;
}

}  // namespace sw::volume
