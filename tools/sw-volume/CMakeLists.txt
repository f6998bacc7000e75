add_executable(sw-volume main.cpp volume_summary.cpp classified_size.cpp info_report.cpp)
target_link_libraries(sw-volume PRIVATE sw_tool_flags sw_compositor sw_volume sw_core CLI11::CLI11
                                        nlohmann_json::nlohmann_json)
target_include_directories(sw-volume PRIVATE ${PROJECT_SOURCE_DIR}/tools)
sw_set_warnings(sw-volume)
