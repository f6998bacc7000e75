add_subdirectory(sw-render)
add_subdirectory(sw-compare)
add_subdirectory(sw-bench)
