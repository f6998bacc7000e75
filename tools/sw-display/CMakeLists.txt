add_executable(sw-display main.cpp display_quality.cpp display_windows.cpp group_rejoin.cpp
                          display_session.cpp timepoint_series.cpp)
target_include_directories(sw-display PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw-display PRIVATE sw_quality_control sw_view_state sw_tool_flags sw_pipes sw_stereo sw_net sw_compositor sw_volume sw_core
                                         CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(sw-display sw-compositor)
sw_set_warnings(sw-display)
