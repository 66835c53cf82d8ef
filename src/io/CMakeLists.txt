add_library(pcan_io
  dataset_io.cpp
  common/atomic_file.cpp
  common/byte_reader.cpp
  common/json_value.cpp
  common/json_writer.cpp
  common/mapped_file.cpp
  common/text_scan.cpp
  packet/labelling_files.cpp
  packet/pcf.cpp
  ply/ply_header.cpp
  ply/ply_reader.cpp
  ply/ply_vertex_layout.cpp
  ply/ply_writer.cpp
  ptx/ptx_reader.cpp
  ptx/ptx_writer.cpp
)
target_link_libraries(pcan_io PUBLIC pcan_core pcan_spatial PRIVATE TBB::tbb pcan_build_flags)
