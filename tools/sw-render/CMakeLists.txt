add_executable(sw-render main.cpp render_options.cpp)
target_link_libraries(sw-render PRIVATE sw_view_state sw_tool_flags sw_net sw_compositor sw_reference sw_volume sw_core CLI11::CLI11
                                        nlohmann_json::nlohmann_json)
target_include_directories(sw-render PRIVATE ${PROJECT_SOURCE_DIR}/tools)
sw_set_warnings(sw-render)
