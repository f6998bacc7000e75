# Factorization, classified RLE volumes, the intermediate image, compositing and the parallel
# compositor. No GL; MPI only in mpi_communicator.cpp, built as its own target.
file(GLOB SW_COMPOSITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SW_COMPOSITOR_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_communicator.cpp)
add_library(sw_compositor ${SW_COMPOSITOR_SOURCES})
# Bit for bit the scalar slab kernel's arithmetic: no fused products (slab_kernel_simd.h).
set_source_files_properties(slab_kernel_simd.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(sw_compositor PUBLIC sw_volume sw_core glm::glm PRIVATE Threads::Threads hwy::hwy)
sw_set_warnings(sw_compositor)

add_library(sw_compositor_mpi mpi_communicator.cpp)
target_link_libraries(sw_compositor_mpi PUBLIC sw_compositor PRIVATE MPI::MPI_CXX)
sw_set_warnings(sw_compositor_mpi)
