# Display geometry of an installation: screens, observer and eyes, off-axis projection, head
# paths, live trackers (UDP, POSIX sockets in tracker_receiver.cpp), configuration files.
# Depends on sw_core and GLM only; toml++ stays private (no public header includes it).
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

add_library(sw_stereo
  check_report.cpp
  config_table.cpp
  display_config.cpp
  dtrack_datagram.cpp
  head_latch.cpp
  head_path.cpp
  observer.cpp
  off_axis_camera.cpp
  off_axis_projection.cpp
  orientation.cpp
  pose_motion.cpp
  screen.cpp
  screen_seams.cpp
  tracker_receiver.cpp
  tracker_recording.cpp
  tracker_settings.cpp
  tracker_table.cpp
  tracker_text.cpp
  udp_line_sample.cpp
  volume_placement.cpp
  volume_visibility.cpp
  wall_grid.cpp
  window_config.cpp)
target_include_directories(sw_stereo PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sw_stereo PUBLIC sw_core glm::glm PRIVATE tomlplusplus::tomlplusplus
                                Threads::Threads)
sw_set_warnings(sw_stereo)
