# Multi-host tests on one machine (docs/multi-host.md): hosts as network namespaces joined by
# veth pairs (tools/netns/sw-netns), label "netns". Each test makes its own namespaces, named
# after its PID, and removes them; where `ip netns add` fails (not root, no CAP_NET_ADMIN) the
# tests skip with the reason. RUN_SERIAL: the tests count frames of a live run, and shaped
# links on a 2-core machine shared with other display tests only measure contention.
include(GoogleTest)

add_executable(multi_host_test multi_host_test.cpp)
target_link_libraries(multi_host_test PRIVATE sw_core sw_test_support nlohmann_json::nlohmann_json
                                              GTest::gtest_main Threads::Threads)
target_include_directories(multi_host_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit
                                                   ${PROJECT_SOURCE_DIR}/tests/egl)
target_compile_definitions(multi_host_test PRIVATE
  SW_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools"
  SW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(multi_host_test sw-display sw-compositor)
sw_set_warnings(multi_host_test)
gtest_discover_tests(multi_host_test PROPERTIES LABELS netns RUN_SERIAL TRUE TIMEOUT 180
                     DISCOVERY_TIMEOUT 60)

# The delay line (tools/netns/delay-line): added latency in the packet path, for kernels without
# sch_netem. One test per check of delay_line_test.py (its docstring states the oracles); each
# exits 77 (skipped, saying why) without root, ip netns or /dev/net/tun.
foreach(check ping tcp link down)
  add_test(NAME netns_delay_line_${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/delay_line_test.py ${check})
  set_tests_properties(netns_delay_line_${check} PROPERTIES LABELS netns SKIP_RETURN_CODE 77
                                                            RUN_SERIAL TRUE TIMEOUT 60)
endforeach()
