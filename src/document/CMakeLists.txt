add_library(pcan_document
  document.cpp
  document_paths.cpp
  dataset_loading.cpp
  index_cache.cpp
  plane_detection_job.cpp
  region_drag.cpp
  screen_drag.cpp
  object_click.cpp
  sphere_drag.cpp
  temporary_selection.cpp
)
target_link_libraries(pcan_document PUBLIC pcan_io pcan_annotation pcan_selection pcan_segmentation pcan_spatial PRIVATE pcan_build_flags)
