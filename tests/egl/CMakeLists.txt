# Headless EGL tests: one executable per *_test.cpp, label "egl". They open the surfaceless
# (Mesa) or device (NVIDIA) platform explicitly and skip with the reason when no EGL context
# can be created, unless SW_REQUIRE_EGL=1 (CI, which has Mesa), where that is a failure.
# RUN_SERIAL: llvmpipe starts a rasteriser thread per core for every context, so parallel
# GL tests on a 2-core machine only measure contention (and the timing test reports times).
include(GoogleTest)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sw_pipes sw_stereo sw_reference sw_compositor sw_volume
                                        sw_core sw_test_support nlohmann_json::nlohmann_json
                                        GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit ${PROJECT_SOURCE_DIR}/tools)
  # The display tests start the programs, so they are built first.
  target_compile_definitions(${name} PRIVATE
    SW_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools"
    SW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} sw-display sw-render sw-compare sw-compositor)
  sw_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS egl RUN_SERIAL TRUE TIMEOUT 300
                       DISCOVERY_TIMEOUT 60)
endforeach()
