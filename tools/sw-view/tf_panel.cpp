#include "sw-view/tf_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>

#include "common/tf_presets.h"
#include "core/error.h"
#include "volume/transfer_function_writer.h"

namespace sw::tools {

bool TfPanel::drawSelectedPoint(std::vector<volume::TfPoint>& points) {
  const int s = mEditor.selected();
  if (s < 0 || s >= static_cast<int>(points.size())) {
    ImGui::TextDisabled("click a point to edit it; click empty space to add, right click deletes");
    return false;
  }
  volume::TfPoint& p = points[static_cast<size_t>(s)];
  float rgb[3] = {static_cast<float>(p.r), static_cast<float>(p.g), static_cast<float>(p.b)};
  float a = static_cast<float>(p.a), v = static_cast<float>(p.v);
  bool changed = ImGui::ColorEdit3("colour", rgb);
  changed |= ImGui::SliderFloat("opacity", &a, 0.0f, 1.0f, "%.3f");
  changed |= ImGui::SliderFloat("value v", &v, 0.0f, 1.0f, "%.3f");
  if (!changed) return false;
  // v stays between the neighbours', so the points stay sorted.
  const size_t k = static_cast<size_t>(s);
  const double low = k > 0 ? points[k - 1].v : 0.0;
  const double high = k + 1 < points.size() ? points[k + 1].v : 1.0;
  p = {std::clamp(static_cast<double>(v), low, high), rgb[0], rgb[1], rgb[2], a};
  return true;
}

bool TfPanel::drawPresets(std::vector<volume::TfPoint>& points) {
  bool changed = false;
  if (ImGui::BeginCombo("preset", "choose...")) {
    for (const TfPreset& preset : tfPresets())
      if (ImGui::Selectable(preset.name.c_str())) {
        points = preset.tf.points();
        mEditor.select(-1);
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

bool TfPanel::drawFile(std::vector<volume::TfPoint>& points) {
  ImGui::InputText("TF file", &mPath);
  bool changed = false;
  try {
    if (ImGui::Button("load TF")) {
      points = volume::TransferFunction::fromFile(mPath).points();
      mEditor.select(-1);
      mMessage = "loaded " + mPath;
      changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("save TF")) {
      writeTransferFunctionFile(volume::TransferFunction(points), mPath);
      mMessage = "saved " + mPath;
    }
  } catch (const Error& e) {
    mMessage = e.what();
  }
  return changed;
}

bool TfPanel::draw(volume::TransferFunction& tf, const std::vector<int64_t>& histogram) {
  std::vector<volume::TfPoint> points = tf.points();
  bool changed = mEditor.draw(points, histogram);
  changed |= drawSelectedPoint(points);
  changed |= drawPresets(points);
  changed |= drawFile(points);
  if (!mMessage.empty()) ImGui::TextWrapped("%s", mMessage.c_str());
  if (!changed) return false;
  try {
    tf = volume::TransferFunction(points, "the edited transfer function");
    return true;
  } catch (const Error& e) {
    mMessage = e.what();
    return false;
  }
}

}  // namespace sw::tools
