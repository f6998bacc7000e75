# Helper processes with bounded waits (child_process.*) and a private Xvfb (xvfb_server.*):
# used by sw-bench (the VTK peer) and by the window tests (tests/window), written once.
add_library(sw_process STATIC child_process.cpp xvfb_server.cpp)
target_include_directories(sw_process PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_process PUBLIC sw_core)
sw_set_warnings(sw_process)
