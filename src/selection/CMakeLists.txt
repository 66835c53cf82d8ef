add_library(pcan_selection
  camera.cpp
  cluster_selection.cpp
  combine.cpp
  dominant_planes.cpp
  object_selection.cpp
  overview_camera.cpp
  pixel_selection.cpp
  plane_continuation.cpp
  region_growing.cpp
  region_hierarchy.cpp
  scan_completion.cpp
  screen_index.cpp
  screen_selection.cpp
  screen_spans.cpp
  shape_selection.cpp
  sort_ids.cpp
)
target_link_libraries(pcan_selection PUBLIC pcan_core pcan_spatial PRIVATE TBB::tbb pcan_build_flags)
# Projector::projectColumns: without trapping math GCC vectorises its clip test (no FP exceptions
# are used anywhere).
set_source_files_properties(camera.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
