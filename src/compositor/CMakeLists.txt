# Factorization, classified RLE volumes, the intermediate image and compositing. No GL, no
# MPI outside the communicator implementation.
file(GLOB SW_COMPOSITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sw_compositor ${SW_COMPOSITOR_SOURCES})
target_link_libraries(sw_compositor PUBLIC sw_volume sw_core glm::glm PRIVATE Threads::Threads)
sw_set_warnings(sw_compositor)
