add_library(pcan_spatial
  grid_normals.cpp
  kd_tree.cpp
  kd_tree_batch.cpp
  kd_tree_build.cpp
  neighbour_graph.cpp
  neighbour_index.cpp
  normal_estimation.cpp
  normal_orientation.cpp
  octree.cpp
  octree_nearby.cpp
  octree_neighbours.cpp
  octree_query.cpp
  tree_normals.cpp
)
target_link_libraries(pcan_spatial PUBLIC pcan_core PRIVATE TBB::tbb pcan_build_flags)
