add_executable(sw-compositor-bench main.cpp)
target_include_directories(sw-compositor-bench PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw-compositor-bench PRIVATE sw_tool_flags sw_net sw_compositor sw_volume sw_core
                                                  CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(sw-compositor-bench sw-compositor)
sw_set_warnings(sw-compositor-bench)
