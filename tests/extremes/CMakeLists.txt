# The extremes suite (docs/shear-warp.md, "The extremes"): shear-warp and the reference ray
# caster at the views, volumes, transfer functions and screens where the numbers usually
# break. One executable for all its files (one link on a loaded machine), ctest label
# "extremes"; the ci test preset runs it with everything else. It is also part of
# sw_unit_tests, so the asan preset builds and runs it under the sanitizers.
include(GoogleTest)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(extremes_suite ${sources} extremes_support.cpp)
target_include_directories(extremes_suite PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/tests/unit/compositor)
target_link_libraries(extremes_suite PRIVATE sw_compositor sw_reference sw_volume sw_core
                                            sw_test_support GTest::gtest_main Threads::Threads)
sw_set_warnings(extremes_suite)
add_dependencies(sw_unit_tests extremes_suite)
# A generous per-test limit (each case measures well under ten seconds on two busy cores),
# so that a hang fails its test instead of stalling CI.
gtest_discover_tests(extremes_suite PROPERTIES LABELS extremes TIMEOUT 120 DISCOVERY_TIMEOUT 60)
