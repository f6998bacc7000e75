# The flags several tools share (render_flags.h, volume_flags.h), one grammar for all of them.
add_library(sw_tool_flags STATIC flag_grammar.cpp render_flags.cpp volume_flags.cpp)
target_include_directories(sw_tool_flags PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(sw_tool_flags PUBLIC sw_net sw_compositor sw_volume sw_core CLI11::CLI11)
sw_set_warnings(sw_tool_flags)
