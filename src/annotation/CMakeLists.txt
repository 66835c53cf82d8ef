add_library(pcan_annotation
  annotation.cpp
  annotation_history.cpp
  export_plan.cpp
  fingerprint.cpp
  groups_after.cpp
)
target_link_libraries(pcan_annotation PUBLIC pcan_core PRIVATE pcan_build_flags)
