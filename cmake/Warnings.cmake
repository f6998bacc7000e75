# Warnings for every project target. SW_WERROR turns them into errors (CI sets it).
option(SW_WERROR "Treat compiler warnings as errors" OFF)

function(sw_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Wunused
                                           -Woverloaded-virtual -Wpedantic -Wconversion
                                           -Wno-sign-conversion -Wdouble-promotion
                                           -Wformat=2 -Wimplicit-fallthrough)
  # GCC 12 at -O3 reports -Wrestrict inside libstdc++'s std::string concatenation, a known
  # false positive (GCC bug 105651); it would fail every -Werror release build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(SW_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
