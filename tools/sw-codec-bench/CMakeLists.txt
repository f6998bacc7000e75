# Codec benchmark on rendered intermediate images (src/net/codec.h); a benchmark, not a test.
add_executable(sw-codec-bench main.cpp)
target_link_libraries(sw-codec-bench PRIVATE sw_tool_flags sw_net sw_compositor sw_volume sw_core CLI11::CLI11
                                             nlohmann_json::nlohmann_json)
target_include_directories(sw-codec-bench PRIVATE ${PROJECT_SOURCE_DIR}/tools)
sw_set_warnings(sw-codec-bench)
