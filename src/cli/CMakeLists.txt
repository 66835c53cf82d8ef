add_executable(pcannotate
  convert_command.cpp
  info_command.cpp
  json_writer.cpp
  main.cpp
  normals_command.cpp
  report.cpp
  terminal_progress.cpp
)
target_link_libraries(pcannotate PRIVATE pcan_io pcan_spatial CLI11::CLI11 pcan_build_flags)
