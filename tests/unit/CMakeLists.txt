# Unit tests: no MPI, no GL. One executable per *_test.cpp, discovered by ctest with the
# label "unit". Tests in volume/ link only the volume module, so they build while the
# reference is being changed; reference/ and tools/ link everything below them.
include(GoogleTest)


add_library(sw_test_support STATIC test_support.cpp)
target_include_directories(sw_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sw_test_support PUBLIC GTest::gtest GTest::gmock sw_core)
sw_set_warnings(sw_test_support)

function(sw_add_unit_tests folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN} sw_test_support GTest::gtest_main
                                          Threads::Threads)
    target_compile_definitions(${name} PRIVATE
      SW_BRAINSMALL_DEN="${SW_BRAINSMALL_DEN}"
      SW_CH2_NII="${SW_CH2_NII}"
      SW_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools"
      SW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    sw_set_warnings(${name})
    if(folder STREQUAL "tools")
      add_dependencies(${name} sw-render sw-compare sw-codec-bench sw-compositor-bench
                       sw-compositor sw-volume)
      # Built only with VolPack (tools/sw-bench/CMakeLists.txt).
      foreach(optional sw-bench sw-volpack-bench)
        if(TARGET ${optional})
          add_dependencies(${name} ${optional})
        endif()
      endforeach()
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

sw_add_unit_tests(volume sw_volume sw_core ZLIB::ZLIB)
sw_add_unit_tests(reference sw_reference sw_volume sw_core)
sw_add_unit_tests(compositor sw_compositor sw_reference sw_volume sw_core)
sw_add_unit_tests(net sw_net sw_compositor sw_volume sw_core)
sw_add_unit_tests(tools sw_tool_flags sw_reference sw_volume sw_core)
sw_add_unit_tests(stereo sw_stereo sw_core)
sw_add_unit_tests(core sw_core)
