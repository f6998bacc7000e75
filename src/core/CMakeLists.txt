add_library(sw_core
  atomic_file.cpp
  camera_spec.cpp
  check.cpp
  image.cpp
  image_io.cpp
  parse.cpp
  text_file.cpp
  progress.cpp
  thread_pool.cpp)
target_include_directories(sw_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sw_core PUBLIC glm::glm Threads::Threads PRIVATE PNG::PNG)
sw_set_warnings(sw_core)
