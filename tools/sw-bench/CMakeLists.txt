# sw-bench trade's scoring (trade_score.h), a library of its own so that its unit test builds
# without VolPack.
add_library(sw_trade_score STATIC trade_score.cpp)
target_include_directories(sw_trade_score PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_trade_score PUBLIC sw_reference sw_core)
sw_set_warnings(sw_trade_score)

# VolPack comparison peer (Debian libvolpack1-dev). Optional: without VolPack the targets are
# skipped and the rest of the build is unaffected.
find_path(VOLPACK_INCLUDE_DIR volpack.h)
find_library(VOLPACK_LIBRARY volpack)
if(NOT VOLPACK_INCLUDE_DIR OR NOT VOLPACK_LIBRARY)
  message(STATUS "VolPack not found (apt-get install libvolpack1-dev): skipping sw-volpack-bench")
  return()
endif()
message(STATUS "VolPack: ${VOLPACK_LIBRARY}")

add_library(sw_volpack_peer STATIC volpack_peer.cpp)
target_include_directories(sw_volpack_peer PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_include_directories(sw_volpack_peer SYSTEM PUBLIC ${VOLPACK_INCLUDE_DIR})
target_link_libraries(sw_volpack_peer PUBLIC sw_volume sw_core ${VOLPACK_LIBRARY})
sw_set_warnings(sw_volpack_peer)

add_executable(sw-volpack-bench volpack_peer_main.cpp)
target_link_libraries(sw-volpack-bench PRIVATE sw_tool_flags sw_volpack_peer sw_volume sw_core CLI11::CLI11
                                               nlohmann_json::nlohmann_json)
sw_set_warnings(sw-volpack-bench)

# The VTK peer is a python script run at benchmark time (Debian python3-vtk9 and xvfb); nothing
# of VTK is needed to build. The script is copied beside the executable, and the source
# tree's path is compiled in for a binary moved elsewhere.
configure_file(vtk_peer.py ${CMAKE_CURRENT_BINARY_DIR}/vtk_peer.py COPYONLY)

add_executable(sw-bench sw_bench_main.cpp bench_summary.cpp shear_warp_series.cpp thread_scaling.cpp vtk_peer.cpp
                        trade_command.cpp trade_knobs.cpp trade_peers.cpp trade_report.cpp
                        trade_run.cpp trade_shear_warp.cpp trade_views.cpp
                        # sw-bench paper (paper_command.h)
                        paper_command.cpp paper_context.cpp paper_report.cpp paper_tools.cpp
                        paper_compositing.cpp paper_codecs.cpp paper_output_size.cpp
                        paper_stereo.cpp)
target_compile_definitions(sw-bench
                           PRIVATE SW_BENCH_VTK_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/vtk_peer.py"
                                   SW_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sw-bench PRIVATE sw_process sw_tool_flags sw_trade_score sw_volpack_peer sw_net sw_compositor sw_reference sw_volume sw_core
                                       CLI11::CLI11 nlohmann_json::nlohmann_json)
sw_set_warnings(sw-bench)
