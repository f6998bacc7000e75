# Real data from Debian packages (tools/install-deps.sh), shared by every test folder.
set(SW_BRAINSMALL_DEN /usr/share/doc/libvolpack1-dev/examples/brainsmall.den)
set(SW_CH2_NII /usr/share/mricron/templates/ch2.nii.gz)
add_subdirectory(unit)
add_subdirectory(mpi)
add_subdirectory(egl)
add_subdirectory(window)
add_subdirectory(bench)
add_subdirectory(lint)
add_subdirectory(formats)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/golden/CMakeLists.txt)
  add_subdirectory(golden)
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md): clang only, so the fuzz preset turns them on.
option(SW_BUILD_FUZZ "Build the libFuzzer targets (needs clang; see the fuzz preset)" OFF)
if(SW_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
