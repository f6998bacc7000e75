# Unit tests: no MPI, no GL. One executable per *_test.cpp, discovered by ctest with the
# label "unit". Tests in volume/ link only the volume module, so they build while the
# reference is being changed; reference/ and tools/ link everything below them.
include(GoogleTest)

# sw_unit_tests builds every unit test and what it needs (the tools the tools/ tests run), and
# nothing else: the asan preset builds only this. sw_tsan_tests builds the tests below that
# run code on several threads (found by grep for std::thread, std::async, ThreadPool and
# LocalGroup, the thread-backed compositor group); the tsan preset builds and runs just those
# (docs/fuzzing.md). Their label is "unit-threads", one label because gtest_discover_tests
# cannot pass a list: ctest -L takes a regular expression, so -L unit still selects them and
# -L threads selects only them.
add_custom_target(sw_unit_tests)
add_custom_target(sw_tsan_tests)
set(SW_THREADED_UNIT_TESTS
    thread_pool_test         # core/thread_pool
    partition_test           # compositing row ranges from several threads into one image
    screen_warp_test         # the CPU warp on a ThreadPool
    codec_test               # encoders run concurrently (they must be reentrant)
    compositor_session_test  # LocalGroup ranks serving a client, pipelined replies
    compositor_knobs_test    # the same, with every compositing knob
    server_robustness_test   # the same, against misbehaving peers
    volume_slots_test        # the same, a group holding several volumes
    session_token_file_test  # a reader refusing a FIFO on another thread
    framing_memory_test      # a sender thread feeding a large message
    frame_sync_test          # pipes::FrameSync's workers, each pipe with a LocalGroup
    frame_sync_setup_test    # the same, a new principal axis mid-run
    shade_table_test)        # a fresh renderer on its own thread as the oracle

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
    add_dependencies(sw_unit_tests ${name})
    set(label unit)
    if(name IN_LIST SW_THREADED_UNIT_TESTS)
      add_dependencies(sw_tsan_tests ${name})
      set(label unit-threads)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

sw_add_unit_tests(volume sw_volume sw_core ZLIB::ZLIB)
sw_add_unit_tests(reference sw_reference sw_volume sw_core)
sw_add_unit_tests(compositor sw_compositor sw_reference sw_volume sw_core)
sw_add_unit_tests(net sw_net sw_compositor sw_volume sw_core)
sw_add_unit_tests(tools sw_quality_control sw_view_state sw_tool_flags sw_trade_score sw_reference sw_volume sw_core)
# sw-display's adaptive quality is compiled into its test from the tool's own source.
target_sources(display_quality_setup_test PRIVATE
               ${PROJECT_SOURCE_DIR}/tools/sw-display/display_quality.cpp)
target_include_directories(display_quality_setup_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(display_quality_setup_test PRIVATE sw_pipes sw_stereo
                      nlohmann_json::nlohmann_json)
sw_add_unit_tests(stereo sw_stereo sw_core)
sw_add_unit_tests(core sw_core)
# pipes/ uses the CPU warp only: it links sw_pipes (and so EGL) but opens no GL context.
sw_add_unit_tests(pipes sw_pipes sw_net sw_compositor sw_volume sw_core)
