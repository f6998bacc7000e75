# The wire protocol, framing, sockets, session tokens, intermediate-image codecs and the
# display-side client library. No MPI, no GL: both ends of the connection link it.
file(GLOB SW_NET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sw_net ${SW_NET_SOURCES})
target_link_libraries(sw_net PUBLIC sw_compositor sw_volume sw_core glm::glm
                             PRIVATE PkgConfig::LZ4 PkgConfig::ZSTD Threads::Threads)
sw_set_warnings(sw_net)
