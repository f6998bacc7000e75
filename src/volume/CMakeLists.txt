# One concept per file; the module's sources are every .cpp here.
file(GLOB SW_VOLUME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sw_volume ${SW_VOLUME_SOURCES})
target_link_libraries(sw_volume PUBLIC sw_core glm::glm PRIVATE ZLIB::ZLIB gdcmMSFF)
sw_set_warnings(sw_volume)
