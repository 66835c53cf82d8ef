add_library(pcan_selection
  combine.cpp
  region_growing.cpp
  shape_selection.cpp
  sort_ids.cpp
)
target_link_libraries(pcan_selection PUBLIC pcan_core pcan_spatial PRIVATE TBB::tbb pcan_build_flags)
