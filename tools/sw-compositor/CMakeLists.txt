add_library(sw_compositor_layout STATIC group_layout.cpp)
target_include_directories(sw_compositor_layout PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_compositor_layout PUBLIC sw_core)
sw_set_warnings(sw_compositor_layout)

add_executable(sw-compositor main.cpp)
target_link_libraries(sw-compositor PRIVATE sw_tool_flags sw_compositor_layout sw_net sw_compositor_mpi
                                            sw_compositor sw_volume sw_core CLI11::CLI11
                                            MPI::MPI_CXX)
sw_set_warnings(sw-compositor)
