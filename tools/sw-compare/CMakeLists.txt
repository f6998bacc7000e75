add_executable(sw-compare main.cpp)
target_include_directories(sw-compare PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw-compare PRIVATE sw_reference sw_core CLI11::CLI11
                                         nlohmann_json::nlohmann_json)
sw_set_warnings(sw-compare)
