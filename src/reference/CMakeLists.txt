# The oracle: depends on volume (and core) alone, shares no code with the renderers it judges.
add_library(sw_reference
  image_metrics.cpp
  ray_caster.cpp
  reference_camera.cpp)
target_link_libraries(sw_reference PUBLIC sw_volume sw_core glm::glm PRIVATE Threads::Threads)
sw_set_warnings(sw_reference)
