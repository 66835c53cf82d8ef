# Google Benchmark programs (STYLE.md section 8): fixed inputs, points per second, results and the
# commands that produce them in docs/performance.md. Nothing here runs in ctest but the oracle
# annotator's own tests (annotator_tests).

# Writes the seeded benchmark inputs (PLY binary/ascii, LAS, PCD, XYZ, PTS and E57 of 1 M and 10 M
# points, a 1 M point PTX) into a folder given on the command line, /tmp/pcan-bench by default:
# never into the source tree.
add_executable(bench_make_clouds make_clouds.cpp)
target_link_libraries(bench_make_clouds PRIVATE pcan_io pcan_e57_builder TBB::tbb pcan_build_flags)

# readPly / readPtx on those files; PCAN_BENCH_DATA names the folder.
add_executable(bench_load bench_load.cpp)
target_link_libraries(bench_load PRIVATE pcan_io benchmark::benchmark pcan_build_flags)

# The same files loaded by PCL and Open3D (scripts/setup-peers installs them); off by default so
# that neither CI nor users need them.
if(PCAN_BUILD_PEER_BENCH)
  add_subdirectory(peers)
endif()

# Octree build, its Morton sort against tbb::parallel_sort, and box, oriented box, sphere and
# frustum queries on the seeded scene of octree_scene.h (docs/performance.md).
add_executable(bench_octree bench_octree.cpp)
target_link_libraries(bench_octree PRIVATE pcan_spatial benchmark::benchmark TBB::tbb pcan_build_flags)

# Normals against the simulator's analytic truth, ours and other programs' (bench_normals_peers).
add_executable(bench_normal_accuracy normal_accuracy.cpp)
target_link_libraries(bench_normal_accuracy PRIVATE pcan_io pcan_spatial pcan_simulation pcan_build_flags)

# The default simulated room, in memory and written as PTX + truth (issue 3: under 5 s).
add_executable(bench_simulate bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE pcan_simulation pcan_io benchmark::benchmark pcan_build_flags)

# Selection tools at issue 4's sizes: region growing on a 2 578 x 1 068 simulated panorama.
add_executable(bench_selection bench_selection.cpp)
target_link_libraries(bench_selection PRIVATE pcan_selection pcan_simulation pcan_spatial benchmark::benchmark
                      pcan_build_flags)
target_include_directories(bench_selection PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The annotation model at issue 5's sizes: a million points added or moved, and undone.
add_executable(bench_annotation bench_annotation.cpp)
target_link_libraries(bench_annotation PRIVATE pcan_annotation benchmark::benchmark pcan_build_flags)

# Segmentation at issue 6's sizes: global planes on 1 M points, six fits on a 50 k selection.
add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE pcan_segmentation pcan_simulation pcan_spatial benchmark::benchmark
                      pcan_build_flags)

# One-click object selection (smooth and cluster modes) on simulated rooms against their truth.
add_executable(bench_one_click_quality one_click_quality.cpp)
target_link_libraries(bench_one_click_quality PRIVATE pcan_selection pcan_simulation pcan_spatial pcan_build_flags)

# The document's kept indexes: 100 region-growing lines of a script, the hierarchy rebuilt for
# each (before) and built once (now).
add_executable(bench_document bench_document.cpp)
target_link_libraries(bench_document PRIVATE pcan_document benchmark::benchmark pcan_build_flags)
target_compile_definitions(bench_document PRIVATE PCAN_SAMPLE_PTX="${PROJECT_SOURCE_DIR}/samples/two-scan-room.ptx")

# Where the grid normals of a simulated room miss the truth: by edge distance, range and facing.
add_executable(bench_normal_misses normal_misses.cpp)
target_link_libraries(bench_normal_misses PRIVATE pcan_spatial pcan_simulation pcan_build_flags)

# The window under Xvfb (issue 14): first frame, UI stalls while loading and detecting planes,
# moving and still frames, memory. Run through tests/gui/under-x.
if(PCAN_BUILD_GUI)
  add_executable(bench_window bench_window.cpp)
  target_link_libraries(bench_window PRIVATE pcan_gui benchmark::benchmark pcan_build_flags)
endif()

# Issue 16: the whole headless pipeline at about 100 M points (a floor of simulated rooms), time and
# peak memory per step; writes about 17 GB into /tmp/pcan-scale. Not in ctest: minutes, 17 GB of memory.
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE pcan_document pcan_segmentation pcan_simulation pcan_spatial pcan_io
                      pcan_build_flags)
target_include_directories(bench_scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Issue 18: the oracle annotator. Its hands (annotator/annotator_tools: only actions a person can
# perform, through the document), its eyes and plan (annotator/oracle_annotator) and the rooms it
# labels (annotator/simulated_room); bench_annotator runs it over rooms and tool sets.
add_library(pcan_annotator_oracle STATIC annotator/annotator_tools.cpp annotator/oracle_annotator.cpp
                                         annotator/simulated_room.cpp)
target_include_directories(pcan_annotator_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcan_annotator_oracle PUBLIC pcan_document pcan_simulation pcan_io PRIVATE pcan_build_flags)
add_executable(bench_annotator bench_annotator.cpp)
target_link_libraries(bench_annotator PRIVATE pcan_annotator_oracle pcan_io pcan_build_flags)
if(PCAN_BUILD_TESTS)
  pcan_add_test(annotator_tests annotator LIBS pcan_annotator_oracle SOURCES annotator/oracle_annotator_test.cpp)
endif()
