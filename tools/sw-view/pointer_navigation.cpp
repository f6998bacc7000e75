#include "sw-view/pointer_navigation.h"

#include <imgui.h>

#include <cmath>
#include <numbers>

#include "common/orbit_camera.h"

namespace sw::tools {

namespace {
constexpr double kZoomPerWheelStep = 0.9;
}  // namespace

bool navigate(CameraSpec& camera) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse || io.DisplaySize.y <= 0.0f) return false;
  const double dx = io.MouseDelta.x / io.DisplaySize.y;
  const double dy = io.MouseDelta.y / io.DisplaySize.y;
  const bool dragged = dx != 0.0 || dy != 0.0;
  bool moved = false;
  const bool panning = ImGui::IsMouseDown(ImGuiMouseButton_Middle) ||
                       (io.KeyShift && ImGui::IsMouseDown(ImGuiMouseButton_Left));
  if (dragged && panning) {
    // Screen y grows downwards; the picture follows the pointer, so the camera moves against it.
    pan(camera, -dx, dy);
    moved = true;
  } else if (dragged && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    // Dragging right turns the volume right: the eye goes left, and likewise up and down.
    orbit(camera, -std::numbers::pi * dx, std::numbers::pi * dy);
    moved = true;
  }
  if (io.MouseWheel != 0.0f) {
    zoom(camera, std::pow(kZoomPerWheelStep, static_cast<double>(io.MouseWheel)));
    moved = true;
  }
  return moved;
}

}  // namespace sw::tools
