add_library(pcan_segmentation
  efficient_ransac.cpp
  plane_detection.cpp
  plane_groups.cpp
)
target_link_libraries(pcan_segmentation PUBLIC pcan_core pcan_annotation PRIVATE CGAL::CGAL TBB::tbb pcan_build_flags)
