# Display pipes: headless EGL contexts, the GL warp and the display side of a frame. The only
# module that links EGL and GL; nothing below it (core, volume, compositor, net) may depend
# on it.
#
# OpenGL ES 3 through libGLESv2 (glvnd dispatches it to Mesa or to the NVIDIA driver,
# whichever vendor owns the current context) rather than desktop GL: the same code and the
# same shader run on Mesa's llvmpipe and on an NVIDIA GPU. CMake 3.25's FindOpenGL has no
# GLES component, so libGLESv2 comes from its pkg-config file (libgles-dev).
#
# Windows (window_output.*, swap_lock.*): GLFW 3 (libglfw3-dev) on X11 with desktop OpenGL
# through GLX, where the window only draws finished images (glDrawPixels, GL 1.x) and a
# GL_STEREO visual is reachable for quad-buffer stereo; EGL has no stereo visuals. glvnd routes
# libGL's and libGLESv2's entry points through one dispatch table per thread, so the GLES warp
# on a worker's EGL context and the window's GLX context on the main thread do not meet.
find_package(OpenGL REQUIRED COMPONENTS EGL GLX OpenGL)
find_package(glfw3 3.3 REQUIRED)
find_package(X11 REQUIRED)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)

file(GLOB SW_PIPES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sw_pipes ${SW_PIPES_SOURCES})
target_link_libraries(sw_pipes PUBLIC sw_net sw_compositor sw_core glm::glm
                               PRIVATE OpenGL::EGL PkgConfig::GLESV2 glfw OpenGL::GL X11::X11
                                       Threads::Threads)
sw_set_warnings(sw_pipes)
