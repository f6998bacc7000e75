# Cross-checks of the volume formats against independent readers and writers (Debian
# python3-vtk9, python3-pydicom).
# A test exits 77 (skipped, with a line saying why) where its Python module is absent.
add_test(NAME vtk_reads_sw_volume_nrrd
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vtk_reads_converted_nrrd.py
                 $<TARGET_FILE:sw-volume> ${CMAKE_CURRENT_BINARY_DIR}/vtk_scratch)
set_tests_properties(vtk_reads_sw_volume_nrrd PROPERTIES LABELS formats SKIP_RETURN_CODE 77
                                                         TIMEOUT 120)

# DICOM series written by pydicom (Debian python3-pydicom), read by sw-volume (docs/dicom.md).
add_test(NAME dicom_series_from_pydicom
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dicom_series_test.py
                 $<TARGET_FILE:sw-volume> ${CMAKE_CURRENT_BINARY_DIR}/dicom_scratch)
set_tests_properties(dicom_series_from_pydicom PROPERTIES LABELS formats SKIP_RETURN_CODE 77
                                                          TIMEOUT 120)
# The same array as a DICOM series (pydicom) and as NIfTI-1 (nibabel) renders alike.
add_test(NAME dicom_renders_like_nifti
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dicom_renders_like_nifti.py
                 $<TARGET_FILE:sw-render> ${CMAKE_CURRENT_BINARY_DIR}/dicom_render_scratch)
set_tests_properties(dicom_renders_like_nifti PROPERTIES LABELS formats SKIP_RETURN_CODE 77
                                                         TIMEOUT 120)
# --orientation header: a marker voxel lands where its header (NRRD RAS/LPS/mirrored/permuted,
# NIfTI sform/qform) says, projected by hand (docs/orientation.md).
add_test(NAME orientation_renders_marker
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/orientation_renders_marker.py
                 $<TARGET_FILE:sw-render> ${CMAKE_CURRENT_BINARY_DIR}/orientation_scratch)
set_tests_properties(orientation_renders_marker PROPERTIES LABELS formats SKIP_RETURN_CODE 77
                                                           TIMEOUT 120)
