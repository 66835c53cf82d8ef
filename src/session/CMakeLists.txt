add_library(pcan_session
  annotation_session.cpp
)
target_link_libraries(pcan_session PUBLIC pcan_io pcan_annotation PRIVATE pcan_build_flags)
