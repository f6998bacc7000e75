# MPI tests: each executable is the display side of a session and starts
# `mpirun ... sw-compositor` itself (net/local_launch.h). Label "mpi". They run in series
# (RUN_SERIAL): several mpirun jobs at once on a 2-core machine only measure contention.
include(GoogleTest)

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sw_test_support sw_net sw_compositor
                                        sw_volume sw_core GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  target_compile_definitions(${name} PRIVATE
    SW_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools"
    SW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SW_COMPOSITOR_PATH="$<TARGET_FILE:sw-compositor>"
    SW_BRAINSMALL_DEN="${SW_BRAINSMALL_DEN}")
  add_dependencies(${name} sw-compositor sw-render)
  # display_private_files_test starts sw-display; sw_bench_paper_mpi_test sw-bench, which
  # starts sw-compositor-bench.
  foreach(tool sw-display sw-bench sw-compositor-bench)
    if(TARGET ${tool})
      add_dependencies(${name} ${tool})
    endif()
  endforeach()
  sw_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS mpi RUN_SERIAL TRUE TIMEOUT 300
                       DISCOVERY_TIMEOUT 60)
endforeach()
