# The flags several tools share (render_flags.h, volume_flags.h), one grammar for all of them.
add_library(sw_tool_flags STATIC flag_grammar.cpp render_flags.cpp volume_flags.cpp)
target_include_directories(sw_tool_flags PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_tool_flags PUBLIC sw_net sw_compositor sw_volume sw_core CLI11::CLI11)
sw_set_warnings(sw_tool_flags)

# What a viewer keeps apart from its window, for sw-view, sw-render --session and the unit
# tests: session files, the interaction quality policy, mouse navigation of a camera, stereo
# eye cameras, the histogram under the TF editor and the TF presets.
add_library(sw_view_state STATIC session_file.cpp session_flags.cpp interaction_quality.cpp orbit_camera.cpp
                                 stereo_cameras.cpp volume_histogram.cpp tf_presets.cpp)
target_link_libraries(sw_view_state PUBLIC sw_tool_flags sw_volume sw_core glm::glm
                                    PRIVATE nlohmann_json::nlohmann_json)
sw_set_warnings(sw_view_state)

# Adaptive quality (quality_controller.h) and its flags, for sw-display, sw-view and the tests.
add_library(sw_quality_control STATIC quality_controller.cpp adaptive_flags.cpp)
target_link_libraries(sw_quality_control PUBLIC sw_tool_flags sw_core CLI11::CLI11)
sw_set_warnings(sw_quality_control)
