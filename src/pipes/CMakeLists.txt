# Display pipes: headless EGL contexts, the GL warp and the display side of a frame. The only
# module that links EGL and GL; nothing below it (core, volume, compositor, net) may depend
# on it.
#
# OpenGL ES 3 through libGLESv2 (glvnd dispatches it to Mesa or to the NVIDIA driver,
# whichever vendor owns the current context) rather than desktop GL: the same code and the
# same shader run on Mesa's llvmpipe and on an NVIDIA GPU. CMake 3.25's FindOpenGL has no
# GLES component, so libGLESv2 comes from its pkg-config file (libgles-dev).
find_package(OpenGL REQUIRED COMPONENTS EGL)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)

file(GLOB SW_PIPES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sw_pipes ${SW_PIPES_SOURCES})
target_link_libraries(sw_pipes PUBLIC sw_net sw_compositor sw_core glm::glm
                               PRIVATE OpenGL::EGL PkgConfig::GLESV2 Threads::Threads)
sw_set_warnings(sw_pipes)
