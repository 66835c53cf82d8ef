add_library(pcan_simulation
  normal_accuracy.cpp
  plane_recovery.cpp
  room_scene.cpp
  scan_simulator.cpp
  scene.cpp
  surfaces.cpp
  truth_files.cpp
)
target_link_libraries(pcan_simulation PUBLIC pcan_core PRIVATE pcan_io TBB::tbb pcan_build_flags)
