cmake_minimum_required(VERSION 3.25)
project(shearwall VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Warnings)
include(Sanitizers)

# Every dependency is a Debian package (see README); nothing is downloaded.
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Highway 1.0 (Debian 12): SIMD kernels compiled for every x86 target and chosen at run time
# (docs/performance.md).
find_package(hwy 1.0 REQUIRED)
# DICOM series (src/volume/dicom_*.cpp, docs/dicom.md); its VTK classes are not used.
set(GDCM_SKIP_USE_VTK ON)
find_package(GDCM 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The C API, called from C++ (the MPI C++ bindings are deprecated).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)

add_subdirectory(src/core)
add_subdirectory(src/volume)
add_subdirectory(src/reference)
add_subdirectory(src/compositor)
add_subdirectory(src/net)
add_subdirectory(src/stereo)
add_subdirectory(src/pipes)
add_subdirectory(tools)

option(SW_BUILD_TESTS "Build the test suite" ON)
if(SW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
