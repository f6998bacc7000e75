#include "sw-view/gui_context.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

namespace sw::tools {

GuiContext::GuiContext(void* glfwWindow) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(glfwWindow), true);
  ImGui_ImplOpenGL2_Init();
}

GuiContext::~GuiContext() {
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void GuiContext::beginFrame() {
  ImGui_ImplOpenGL2_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void GuiContext::endFrame(bool show) {
  ImGui::Render();
  if (show) ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace sw::tools
