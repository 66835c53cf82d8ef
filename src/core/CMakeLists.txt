add_library(pcan_core
  dataset.cpp
  dataset_summary.cpp
  error.cpp
  labelling.cpp
  panoramic_map.cpp
  point_flags.cpp
  point_cloud.cpp
  primitive.cpp
  primitive_geometry.cpp
  scalar_type.cpp
)
target_include_directories(pcan_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcan_core PUBLIC Eigen3::Eigen PRIVATE pcan_build_flags)
