add_library(pcan_spatial kd_tree.cpp)
    target_link_libraries(pcan_spatial PUBLIC pcan_core PRIVATE nanoflann::nanoflann pcan_build_flags)
