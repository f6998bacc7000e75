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
foreach(kind ${kinds})
  add_test(NAME bench_smoke_${kind}
           COMMAND /usr/bin/python3 ${check} ${kind} --tools-dir ${PROJECT_BINARY_DIR}/tools
                   --work-dir ${work} --volpack-volume ${SW_BRAINSMALL_DEN})
  set_tests_properties(bench_smoke_${kind} PROPERTIES LABELS bench-smoke TIMEOUT 180
                                                      RUN_SERIAL TRUE)
endforeach()
