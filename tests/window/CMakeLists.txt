# Window tests under Xvfb, label "window": each test process starts its own Xvfb
# (tools/process/xvfb_server.h: -displayfd picks a free display number, every wait bounded)
# and stops it at the end. They need xvfb (tools/install-deps.sh --tests) and Mesa's GLX
# (tools/install-deps.sh); CI runs them. RUN_SERIAL for the reason tests/egl gives (llvmpipe's threads per context).
include(GoogleTest)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sw_pipes sw_process sw_core sw_test_support
                                        nlohmann_json::nlohmann_json GTest::gtest_main
                                        Threads::Threads)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit
                                             ${PROJECT_SOURCE_DIR}/tests/egl)
  target_compile_definitions(${name} PRIVATE
    SW_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools"
    SW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} sw-display sw-compositor sw-view sw-render)
  sw_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS window RUN_SERIAL TRUE TIMEOUT 120
                       DISCOVERY_TIMEOUT 60)
endforeach()
# sw-view's list of the settings compositor ranks cannot take, checked beside its end-to-end runs.
target_sources(sw_view_ranks_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/sw-view/rank_settings.cpp)
target_include_directories(sw_view_ranks_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_view_ranks_test PRIVATE sw_tool_flags)
