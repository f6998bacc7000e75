# libFuzzer targets (docs/fuzzing.md), built by the `fuzz` presets only: clang-14, every
# library compiled with -fsanitize=fuzzer-no-link plus address and undefined (SW_SANITIZE),
# each target linked with -fsanitize=fuzzer. One executable per target, with the bound on its
# input length; a ctest test per target (label fuzz) runs it for a few seconds over its seed
# corpus, tests/fuzz/corpus/<target>/, which holds every input that ever crashed it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SW_BUILD_FUZZ needs clang (libFuzzer); use the fuzz preset")
endif()

# Seconds each smoke test fuzzes (on top of running the corpus once).
set(SW_FUZZ_SMOKE_SECONDS 5 CACHE STRING "Seconds of fuzzing per target in the fuzz tests")

add_library(sw_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(sw_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
sw_set_warnings(sw_fuzz_support)

add_custom_target(sw_fuzz_targets)
set(SW_FUZZ_TARGET_LIST "")

# sw_add_fuzz_target(NAME MAX_LEN LIBRARIES...): NAME.cpp built into NAME.
function(sw_add_fuzz_target name max_len)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sw_fuzz_support ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  sw_set_warnings(${name})
  add_dependencies(sw_fuzz_targets ${name})
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
  add_test(NAME ${name}_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${scratch} ${max_len}
                   ${SW_FUZZ_SMOKE_SECONDS})
  set_tests_properties(${name}_smoke PROPERTIES LABELS fuzz TIMEOUT 120)
  set(SW_FUZZ_TARGET_LIST "${SW_FUZZ_TARGET_LIST}${name} ${max_len}\n" PARENT_SCOPE)
endfunction()

sw_add_fuzz_target(nrrd_reader_fuzz 65536 sw_volume)
sw_add_fuzz_target(nifti_reader_fuzz 65536 sw_volume)
sw_add_fuzz_target(den_reader_fuzz 16384 sw_volume)
sw_add_fuzz_target(raw_reader_fuzz 16384 sw_volume)
sw_add_fuzz_target(metaimage_reader_fuzz 65536 sw_volume)
sw_add_fuzz_target(transfer_function_fuzz 16384 sw_volume)
sw_add_fuzz_target(display_config_fuzz 16384 sw_stereo)
sw_add_fuzz_target(tracker_csv_fuzz 16384 sw_stereo)
sw_add_fuzz_target(tracker_datagram_fuzz 32768 sw_stereo)
sw_add_fuzz_target(protocol_decode_fuzz 65536 sw_net)
sw_add_fuzz_target(framing_fuzz 16384 sw_net)
sw_add_fuzz_target(codec_decode_fuzz 70000 sw_net)

# For tools/fuzz.sh: each target's name and input bound, one a line.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.txt "${SW_FUZZ_TARGET_LIST}")

# Writes the generated seeds of tests/fuzz/corpus (docs/fuzzing.md); not run by any test.
add_executable(sw-fuzz-seeds seed_corpus.cpp)
target_link_libraries(sw-fuzz-seeds PRIVATE sw_net sw_volume ZLIB::ZLIB)
# The frame reply the protocol unit tests also start from (tests/unit/net/sample_frame_reply.h).
target_include_directories(sw-fuzz-seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
sw_set_warnings(sw-fuzz-seeds)
add_dependencies(sw_fuzz_targets sw-fuzz-seeds)
