#include "sw-view/settings_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sw-view/view_options.h"

namespace sw::tools {

namespace {

// ImGui edits floats; the session holds doubles.
bool sliderDouble(const char* label, double& value, float low, float high, const char* format,
                  ImGuiSliderFlags flags = 0) {
  float f = static_cast<float>(value);
  if (!ImGui::SliderFloat(label, &f, low, high, format, flags)) return false;
  value = f;
  return true;
}

}  // namespace

bool SettingsPanel::drawRender(Session& session) {
  RenderChoices& r = session.render;
  // The slider stays inside the flag's range (0, 16]; 4 is already far finer than a screen.
  bool changed = sliderDouble("quality", r.quality, 0.125f, 4.0f, "%.3f px/voxel",
                              ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  int interp = r.interpolation == compositor::Interpolation::kNearest ? 0 : 1;
  if (ImGui::Combo("interpolation", &interp, "nearest\0bilinear\0")) {
    r.interpolation =
        interp == 0 ? compositor::Interpolation::kNearest : compositor::Interpolation::kBilinear;
    changed = true;
  }
  int correction = static_cast<int>(r.opacityCorrection);  // off, frame, ray
  if (ImGui::Combo("opacity correction", &correction, "off\0per frame\0per ray\0")) {
    r.opacityCorrection = static_cast<compositor::OpacityCorrection>(correction);
    changed = true;
  }
  int classification = r.classification == compositor::Classification::kPost ? 0 : 1;
  if (ImGui::Combo("classification", &classification, "post\0pre-integrated\0")) {
    r.classification = classification == 0 ? compositor::Classification::kPost
                                           : compositor::Classification::kPreIntegrated;
    changed = true;
  }
  changed |= ImGui::SliderInt("slice samples (0: auto)", &r.sliceSamples, 0,
                              compositor::kMaxSliceSamples, "%d", ImGuiSliderFlags_AlwaysClamp);
  changed |= sliderDouble("early termination", r.earlyTermination, 0.5f, 1.0f, "%.3f",
                          ImGuiSliderFlags_AlwaysClamp);
  float bg[3] = {static_cast<float>(r.background.r), static_cast<float>(r.background.g),
                 static_cast<float>(r.background.b)};
  if (ImGui::ColorEdit3("background", bg)) {
    r.background = {bg[0], bg[1], bg[2]};
    changed = true;
  }
  return changed;
}

bool SettingsPanel::drawProjection(Session& session) {
  CameraSpec& c = session.camera;
  int parallel = c.projection == Projection::kParallel ? 1 : 0;
  bool changed = ImGui::Combo("projection", &parallel, "perspective\0parallel\0");
  c.projection = parallel ? Projection::kParallel : Projection::kPerspective;
  if (c.projection == Projection::kPerspective)
    changed |=
        sliderDouble("fovy", c.fovyDeg, 5.0f, 120.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp);
  else
    changed |= sliderDouble("view height", c.orthoHeight, 0.05f, 10.0f, "%.3f",
                            ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  return changed;
}

bool SettingsPanel::drawStereo(Session& session, pipes::StereoMode& stereo) {
  // quad-buffer: the frame loop opens a new window with a GL_STEREO visual (or says why not).
  static const char* const kModes[] = {"mono", "side-by-side", "top-bottom", "anaglyph",
                                       "quad-buffer"};
  int current = 0;
  for (int i = 0; i < 5; ++i)
    if (session.stereo == kModes[i]) current = i;
  bool changed = false;
  if (ImGui::Combo("stereo", &current, kModes, 5)) {
    session.stereo = kModes[current];
    stereo = *viewStereoMode(session.stereo);
    changed = true;
  }
  if (stereo != pipes::StereoMode::kMono)
    changed |= sliderDouble("eye separation", session.eyeSeparation, 0.0f, 0.2f, "%.3f",
                            ImGuiSliderFlags_AlwaysClamp);
  return changed;
}

PanelActions SettingsPanel::draw(Session& session, pipes::StereoMode& stereo) {
  PanelActions actions;
  actions.changed = drawRender(session);
  actions.changed |= drawProjection(session);
  actions.changed |= drawStereo(session, stereo);
  ImGui::Separator();
  ImGui::InputText("session", &mSessionPath);
  actions.saveSession = ImGui::Button("save session");
  ImGui::SameLine();
  actions.loadSession = ImGui::Button("load session");
  if (!mMessage.empty()) ImGui::TextWrapped("%s", mMessage.c_str());
  return actions;
}

}  // namespace sw::tools
