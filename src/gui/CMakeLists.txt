# The window (issue 14). Only pcan_gui and pointcloudannotator link Qt; every rule they apply
# lives in the core libraries below them.
add_library(pcan_gui STATIC
  app/application.cpp
  app/group_colours.cpp
  app/main_window.cpp
  app/main_window_annotating.cpp
  app/main_window_objects.cpp
  app/main_window_segmentation.cpp
  app/selection_tools.cpp
  app/session.cpp
  panels/group_list_model.cpp
  panels/groups_panel.cpp
  panels/label_keys.cpp
  panels/segmentation_panel.cpp
  panorama/panorama_picture.cpp
  panorama/panorama_view.cpp
  tasks/task_runner.cpp
  viewer3d/chunk_positions.cpp
  viewer3d/draw_order.cpp
  viewer3d/orbit_camera.cpp
  viewer3d/point_colouring.cpp
  viewer3d/point_view.cpp
  viewer3d/prepared_cloud.cpp
)
set_target_properties(pcan_gui PROPERTIES AUTOMOC ON)
target_include_directories(pcan_gui PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcan_gui
  PUBLIC pcan_document Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE TBB::tbb pcan_build_flags)

add_executable(pointcloudannotator app/main.cpp)
target_link_libraries(pointcloudannotator PRIVATE pcan_gui pcan_build_flags)
