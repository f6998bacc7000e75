# Cross-checks of the volume formats against independent readers (Debian python3-vtk9).
# A test exits 77 (skipped, with a line saying why) where its Python module is absent.
add_test(NAME vtk_reads_sw_volume_nrrd
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vtk_reads_converted_nrrd.py
                 $<TARGET_FILE:sw-volume> ${CMAKE_CURRENT_BINARY_DIR}/vtk_scratch)
set_tests_properties(vtk_reads_sw_volume_nrrd PROPERTIES LABELS formats SKIP_RETURN_CODE 77
                                                         TIMEOUT 120)
