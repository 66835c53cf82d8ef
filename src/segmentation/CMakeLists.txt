find_package(CGAL REQUIRED)
add_library(pcan_segmentation
  efficient_ransac.cpp
  plane_detection.cpp
)
target_link_libraries(pcan_segmentation PUBLIC pcan_core PRIVATE CGAL::CGAL TBB::tbb pcan_build_flags)
