add_executable(pcannotate
  annotate_command.cpp
  convert_command.cpp
  info_command.cpp
  labels_command.cpp
  main.cpp
  normals_command.cpp
  number_lists.cpp
  ops_script.cpp
  render_command.cpp
  report.cpp
  segment_command.cpp
  select_command.cpp
  select_tools.cpp
  simulate_command.cpp
  terminal_progress.cpp
)
target_link_libraries(pcannotate PRIVATE pcan_session pcan_segmentation pcan_io pcan_spatial pcan_selection pcan_simulation CLI11::CLI11 pcan_build_flags)
