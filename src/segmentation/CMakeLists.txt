add_library(pcan_segmentation
  cylinder_seed.cpp
  efficient_ransac.cpp
  plane_detection.cpp
  result_groups.cpp
  primitive_refit.cpp
  quadric_fit.cpp
  region_growing_planes.cpp
  shape_fitting.cpp
)
target_link_libraries(pcan_segmentation PUBLIC pcan_core pcan_annotation PRIVATE pcan_spatial CGAL::CGAL TBB::tbb pcan_build_flags)
