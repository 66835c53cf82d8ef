include(GoogleTest)

add_library(pcan_test_support STATIC support/test_support.cpp)
target_include_directories(pcan_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pcan_test_support PUBLIC
  PCAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  PCAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PCAN_SAMPLE_PTX="${PROJECT_SOURCE_DIR}/samples/two-scan-room.ptx")
target_link_libraries(pcan_test_support PUBLIC pcan_core pcan_e57_builder GTest::gtest PRIVATE pcan_build_flags)

# pcan_add_test(NAME LABEL LIBS... SOURCES ...): one gtest binary, its tests registered with ctest.
function(pcan_add_test name label)
  cmake_parse_arguments(T "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} pcan_test_support GTest::gtest_main pcan_build_flags)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

pcan_add_test(core_tests core LIBS pcan_core SOURCES
  core/point_cloud_test.cpp
  core/labelling_test.cpp
  core/dataset_summary_test.cpp
  core/primitive_geometry_test.cpp
  core/listener_list_test.cpp
  core/error_test.cpp
  core/point_flags_test.cpp
)
pcan_add_test(spatial_tests spatial LIBS pcan_spatial pcan_io pcan_simulation SOURCES
  spatial/kd_tree_test.cpp
  spatial/normal_estimation_test.cpp
  spatial/octree_test.cpp
  spatial/range_jump_test.cpp
  spatial/normal_accuracy_test.cpp
  spatial/surface_normal_accuracy_test.cpp
)
pcan_add_test(io_tests io LIBS pcan_io pcan_document TBB::tbb SOURCES
  io/atomic_file_test.cpp
  io/text_scan_test.cpp
  io/ply_reader_test.cpp
  io/ply_writer_test.cpp
  io/ptx_reader_test.cpp
  io/pcd_reader_test.cpp
  io/e57_reader_test.cpp
  io/las_reader_test.cpp
  io/text_readers_test.cpp
  io/packet_test.cpp
  io/json_value_test.cpp
  io/selection_inputs_test.cpp
  io/label_list_test.cpp
  io/real_data_test.cpp
)
pcan_add_test(simulation_tests simulation LIBS pcan_simulation pcan_io SOURCES
  simulation/surfaces_test.cpp
  simulation/scan_simulator_test.cpp
  simulation/ptx_round_trip_test.cpp
  simulation/truth_files_test.cpp
)
pcan_add_test(selection_tests selection LIBS pcan_selection pcan_simulation SOURCES
  selection/cluster_selection_test.cpp
  selection/object_selection_test.cpp
  selection/overview_camera_test.cpp
  selection/region_growing_test.cpp
  selection/scan_completion_test.cpp
  selection/screen_selection_test.cpp
  selection/shape_selection_test.cpp
)
pcan_add_test(annotation_tests annotation LIBS pcan_annotation pcan_io pcan_document SOURCES
  annotation/annotation_test.cpp
  annotation/annotation_property_test.cpp
  annotation/export_test.cpp
  annotation/journal_test.cpp
)
pcan_add_test(document_tests document LIBS pcan_document TBB::tbb SOURCES
  document/document_test.cpp
  document/region_drag_test.cpp
)
pcan_add_test(segmentation_tests segmentation LIBS pcan_segmentation pcan_simulation SOURCES
  segmentation/plane_detection_test.cpp
  segmentation/quadric_fit_test.cpp
  segmentation/result_groups_test.cpp
  segmentation/shape_fitting_test.cpp
)
pcan_add_test(cli_tests cli LIBS pcan_io ZLIB::ZLIB SOURCES cli/pcannotate_test.cpp cli/output_safety_test.cpp cli/messages_test.cpp)
target_compile_definitions(cli_tests PRIVATE PCAN_CLI_PATH="$<TARGET_FILE:pcannotate>")
add_dependencies(cli_tests pcannotate)
pcan_add_test(cli_script_tests cli LIBS pcan_io SOURCES cli/annotate_script_test.cpp)
target_compile_definitions(cli_script_tests PRIVATE PCAN_CLI_PATH="$<TARGET_FILE:pcannotate>")
add_dependencies(cli_script_tests pcannotate)

# The simulation's files read by an independent Python reader written from docs/formats.md.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME SimulationTruth.PythonReaderAgreesWithTheFormatPage
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/simulation/check_truth.py $<TARGET_FILE:pcannotate>
          ${CMAKE_CURRENT_BINARY_DIR}/check_truth)
set_tests_properties(SimulationTruth.PythonReaderAgreesWithTheFormatPage PROPERTIES LABELS cli)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/check_truth)

if(PCAN_FUZZ)
  message(STATUS "fuzz targets are built from tests/fuzz")
endif()

if(PCAN_BUILD_GUI)
  # The window's tests (label gui): Qt Test, under Xvfb with Mesa's software OpenGL
  # (tests/gui/under-x runs them on the display there is, or a fresh Xvfb).
  add_executable(gui_tests gui/main_window_test.cpp)
  set_target_properties(gui_tests PROPERTIES AUTOMOC ON)
  target_compile_definitions(gui_tests PRIVATE PCAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_link_libraries(gui_tests PRIVATE pcan_gui pcan_simulation pcan_io Qt6::Test pcan_build_flags)
  add_test(NAME gui_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gui/under-x $<TARGET_FILE:gui_tests>)
  set_tests_properties(gui_tests PROPERTIES LABELS gui TIMEOUT 600)
  # The window's arithmetic, no display needed.
  pcan_add_test(gui_parts_tests gui LIBS pcan_gui SOURCES gui/view_parts_test.cpp)
endif()
