add_library(pcan_spatial
  grid_normals.cpp
  kd_tree.cpp
  normal_estimation.cpp
  normal_orientation.cpp
  octree.cpp
  octree_query.cpp
  tree_normals.cpp
)
target_link_libraries(pcan_spatial PUBLIC pcan_core PRIVATE nanoflann::nanoflann TBB::tbb pcan_build_flags)
