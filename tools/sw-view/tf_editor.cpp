#include "sw-view/tf_editor.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace sw::tools {

namespace {

constexpr float kCanvasHeight = 140.0f;
constexpr float kStripHeight = 12.0f;
constexpr float kPointRadius = 5.0f;

struct Canvas {
  ImVec2 origin, size;  // top-left corner and size, screen pixels
  ImVec2 at(double v, double a) const {
    return {origin.x + static_cast<float>(v) * size.x,
            origin.y + (1.0f - static_cast<float>(a)) * size.y};
  }
  double vAt(float x) const { return std::clamp((x - origin.x) / size.x, 0.0f, 1.0f); }
  double aAt(float y) const { return std::clamp(1.0f - (y - origin.y) / size.y, 0.0f, 1.0f); }
};

ImU32 colourOf(double r, double g, double b, double a = 1.0) {
  return ImGui::GetColorU32(ImVec4(static_cast<float>(r), static_cast<float>(g),
                                   static_cast<float>(b), static_cast<float>(a)));
}

void drawHistogram(ImDrawList* list, const Canvas& c, const std::vector<int64_t>& histogram) {
  if (histogram.empty()) return;
  const int64_t peak = *std::max_element(histogram.begin(), histogram.end());
  if (peak <= 0) return;
  const double logPeak = std::log1p(static_cast<double>(peak));
  const float binWidth = c.size.x / static_cast<float>(histogram.size());
  for (size_t i = 0; i < histogram.size(); ++i) {
    const float h = static_cast<float>(std::log1p(static_cast<double>(histogram[i])) / logPeak);
    const float x = c.origin.x + static_cast<float>(i) * binWidth;
    list->AddRectFilled({x, c.origin.y + (1.0f - h) * c.size.y},
                        {x + binWidth, c.origin.y + c.size.y}, colourOf(0.45, 0.45, 0.5, 0.6));
  }
}

void drawCurveAndStrip(ImDrawList* list, const Canvas& c,
                       const std::vector<volume::TfPoint>& points) {
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const volume::TfPoint& p = points[i];
    const volume::TfPoint& q = points[i + 1];
    list->AddLine(c.at(p.v, p.a), c.at(q.v, q.a), colourOf(1, 1, 1), 1.5f);
    const float y = c.origin.y + c.size.y + 2.0f;
    list->AddRectFilledMultiColor({c.at(p.v, 0).x, y}, {c.at(q.v, 0).x, y + kStripHeight},
                                  colourOf(p.r, p.g, p.b), colourOf(q.r, q.g, q.b),
                                  colourOf(q.r, q.g, q.b), colourOf(p.r, p.g, p.b));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const volume::TfPoint& p = points[i];
    list->AddCircleFilled(c.at(p.v, p.a), kPointRadius, colourOf(p.r, p.g, p.b));
    list->AddCircle(c.at(p.v, p.a), kPointRadius, colourOf(1, 1, 1), 0, 1.0f);
  }
}

// The point under the mouse, or -1.
int pointAt(const Canvas& c, const std::vector<volume::TfPoint>& points, ImVec2 mouse) {
  for (size_t i = 0; i < points.size(); ++i) {
    const ImVec2 p = c.at(points[i].v, points[i].a);
    const float dx = p.x - mouse.x, dy = p.y - mouse.y;
    const float reach = 2.0f * kPointRadius;  // a little more than the dot, easier to hit
    if (dx * dx + dy * dy <= reach * reach) return static_cast<int>(i);
  }
  return -1;
}

// A new point at (v, a), coloured as the function is at v; returns its index.
int addPoint(std::vector<volume::TfPoint>& points, double v, double a) {
  const glm::dvec4 colour = volume::TransferFunction(points).evaluate(v);
  const auto after = std::upper_bound(points.begin(), points.end(), v,
                                      [](double x, const volume::TfPoint& p) { return x < p.v; });
  const auto added = points.insert(after, {v, colour.r, colour.g, colour.b, a});
  return static_cast<int>(added - points.begin());
}

void dragPoint(const Canvas& c, std::vector<volume::TfPoint>& points, int i, ImVec2 mouse) {
  const size_t k = static_cast<size_t>(i);
  const double low = k > 0 ? points[k - 1].v : 0.0;
  const double high = k + 1 < points.size() ? points[k + 1].v : 1.0;
  points[k].v = std::clamp(c.vAt(mouse.x), low, high);
  points[k].a = c.aAt(mouse.y);
}

}  // namespace

bool TfEditor::draw(std::vector<volume::TfPoint>& points, const std::vector<int64_t>& histogram) {
  Canvas c{ImGui::GetCursorScreenPos(),
           {std::max(100.0f, ImGui::GetContentRegionAvail().x), kCanvasHeight}};
  ImGui::InvisibleButton("tf-canvas", {c.size.x, c.size.y + kStripHeight + 2.0f},
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImDrawList* list = ImGui::GetWindowDrawList();
  list->AddRectFilled(c.origin, {c.origin.x + c.size.x, c.origin.y + c.size.y},
                      colourOf(0.08, 0.08, 0.1));
  drawHistogram(list, c, histogram);
  drawCurveAndStrip(list, c, points);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  bool changed = false;
  if (ImGui::IsItemHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    mDragging = pointAt(c, points, mouse);
    if (mDragging < 0 && mouse.y <= c.origin.y + c.size.y) {
      mDragging = addPoint(points, c.vAt(mouse.x), c.aAt(mouse.y));
      changed = true;
    }
    mSelected = mDragging;
  }
  if (mDragging >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left) &&
      (ImGui::GetIO().MouseDelta.x != 0.0f || ImGui::GetIO().MouseDelta.y != 0.0f)) {
    dragPoint(c, points, mDragging, mouse);
    changed = true;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) mDragging = -1;
  if (ImGui::IsItemHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && points.size() > 1)
    if (const int hit = pointAt(c, points, mouse); hit >= 0) {
      points.erase(points.begin() + hit);
      mSelected = mDragging = -1;
      changed = true;
    }
  return changed;
}

}  // namespace sw::tools
