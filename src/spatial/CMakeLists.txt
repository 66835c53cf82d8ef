add_library(pcan_spatial kd_tree.cpp normal_estimation.cpp)
    target_link_libraries(pcan_spatial PUBLIC pcan_core PRIVATE nanoflann::nanoflann TBB::tbb pcan_build_flags)
