# sw-view: GLFW (through pipes/window_output.h) and Dear ImGui from Debian's libimgui-dev
# 1.86, which ships the headers and one static library holding the core and its backends
# (we use imgui_impl_glfw and imgui_impl_opengl2); its pkg-config file adds stb, which the
# font atlas uses.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(glfw3 3.3 REQUIRED)

add_executable(sw-view main.cpp view_options.cpp view_app.cpp view_renderer.cpp gui_context.cpp
                       tf_editor.cpp tf_panel.cpp settings_panel.cpp stats_overlay.cpp
                       pointer_navigation.cpp framebuffer_capture.cpp rank_flags.cpp
                       rank_settings.cpp rank_compositing.cpp view_rate.cpp)
target_include_directories(sw-view PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw-view PRIVATE sw_quality_control sw_view_state sw_tool_flags sw_pipes sw_net
                                      sw_compositor sw_volume
                                      sw_core PkgConfig::IMGUI glfw OpenGL::GL CLI11::CLI11)
sw_set_warnings(sw-view)
