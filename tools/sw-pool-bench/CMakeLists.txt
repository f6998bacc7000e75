# Thread-pool dispatch benchmark (src/core/thread_pool.h); a benchmark, not a test.
add_executable(sw-pool-bench main.cpp)
target_link_libraries(sw-pool-bench PRIVATE sw_core CLI11::CLI11 Threads::Threads)
sw_set_warnings(sw-pool-bench)
