# Benchmark smoke runs, label "bench-smoke": every benchmark program on a tiny case for two
# frames (check_bench_smoke.py says what each checks; never a time). They need
# /usr/bin/python3 (standard library only). sw-compositor-bench starts mpirun itself; the
# runs go one at a time (RUN_SERIAL), as the MPI tests do. tools/sw-stereo-bench.sh is not
# run: it has no frame-count option (90 frames on three configurations, up to 8 pipes).
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_smoke.py)
set(work ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke)

set(kinds sw-codec-bench sw-compositor-bench sw-pool-bench)
if(TARGET sw-bench)  # VolPack found (tools/sw-bench/CMakeLists.txt)
  list(APPEND kinds sw-bench volpack)
endif()
# sw-bench trade --quick's JSON through tools/plot_trade.py (python3-matplotlib, --tests): the
# plot is written and is a PNG. The JSON's own checks are sw_bench_trade_cli_test's.
if(TARGET sw-bench)
  add_test(NAME bench_smoke_trade_plot
           COMMAND sh -c "timeout 120 $<TARGET_FILE:sw-bench> trade --quick --json \"$1/trade.json\" \
                          > /dev/null && timeout 120 /usr/bin/python3 \"$2\" \"$1/trade.json\" \
                          \"$1/trade.png\" && head -c 8 \"$1/trade.png\" | grep -q PNG"
                   sh ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tools/plot_trade.py)
  set_tests_properties(bench_smoke_trade_plot PROPERTIES LABELS bench-smoke TIMEOUT 240)
endif()
foreach(kind ${kinds})
  add_test(NAME bench_smoke_${kind}
           COMMAND /usr/bin/python3 ${check} ${kind} --tools-dir ${PROJECT_BINARY_DIR}/tools
                   --work-dir ${work} --volpack-volume ${SW_BRAINSMALL_DEN})
  set_tests_properties(bench_smoke_${kind} PROPERTIES LABELS bench-smoke TIMEOUT 180
                                                      RUN_SERIAL TRUE)
endforeach()
