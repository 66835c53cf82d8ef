# bench_peers: PointCloudAnnotator, PCL and Open3D loading the same file (docs/performance.md).
# Only with -DPCAN_BUILD_PEER_BENCH=ON; scripts/setup-peers installs libpcl-dev and libopen3d-dev.

# Debian 12 workaround: PCLConfig.cmake always calls find_package(VTK), and VTK 9.1's exported
# VTK::mpi lists MPI::MPI_C in its link interface without finding MPI itself, so generation fails
# with 'The link interface of target "VTK::mpi" contains: MPI::MPI_C but the target was not
# found'. FindMPI cannot supply it in this C++-only project (it searches MPI_C only when C is
# enabled), and nothing here uses VTK or MPI: an empty stand-in target is enough.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
find_package(PCL 1.12 REQUIRED COMPONENTS common io features search kdtree)
find_package(Open3D REQUIRED)

add_executable(bench_peers bench_peers.cpp)
# Only the two PCL libraries the loader needs (not ${PCL_LIBRARIES}, which drags in all of VTK).
target_link_libraries(bench_peers PRIVATE pcan_io pcl_common pcl_io Open3D::Open3D TBB::tbb pcan_build_flags)
target_include_directories(bench_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# bench_normals_peers, bench_kdtree_peers: normal estimation and k-d tree queries by ours, Open3D,
# PCL, CGAL and raw nanoflann (docs/performance.md). CGAL (libcgal-dev, header-only) only
# here: CGAL::TBB_support defines CGAL_LINKED_WITH_TBB so that pca_estimate_normals runs in
# parallel; OpenMP only to set Open3D's thread count (omp_set_num_threads).
find_package(CGAL REQUIRED)
include(CGAL_TBB_support)
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_executable(bench_normals_peers bench_normals_peers.cpp)
target_link_libraries(bench_normals_peers PRIVATE pcan_spatial pcan_io pcl_common pcl_features pcl_search pcl_kdtree
                      Open3D::Open3D CGAL::CGAL CGAL::TBB_support TBB::tbb OpenMP::OpenMP_CXX pcan_build_flags)
target_include_directories(bench_normals_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(bench_normals_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# Raw nanoflann, the k-d tree our own replaced (kd_tree_build.cpp says why), for comparison.
find_package(nanoflann REQUIRED)
add_executable(bench_kdtree_peers bench_kdtree_peers.cpp)
target_link_libraries(bench_kdtree_peers PRIVATE pcan_spatial pcan_io pcl_common pcl_kdtree Open3D::Open3D
                      nanoflann::nanoflann TBB::tbb pcan_build_flags)
target_include_directories(bench_kdtree_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(bench_kdtree_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# bench_octree_peers: our Octree against PCL's OctreePointCloudSearch (docs/performance.md).
# A second find_package(PCL) only looks for the components not found yet.
find_package(PCL 1.12 REQUIRED COMPONENTS common octree)
add_executable(bench_octree_peers bench_octree_peers.cpp)
target_link_libraries(bench_octree_peers PRIVATE pcan_spatial pcl_common pcl_octree TBB::tbb pcan_build_flags)
target_include_directories(bench_octree_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(bench_octree_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# bench_selection_peers: sphere and box selections against PCL's octree and raw nanoflann.
add_executable(bench_selection_peers bench_selection_peers.cpp)
target_link_libraries(bench_selection_peers PRIVATE pcan_selection pcl_common pcl_octree nanoflann::nanoflann
                      pcan_build_flags)
target_include_directories(bench_selection_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(bench_selection_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# bench_planes_peers: global plane detection against CGAL as it is, Open3D SegmentPlane and PCL
# SACSegmentation, each repeated until fewer than 1 % of the points remain.
find_package(PCL 1.12 REQUIRED COMPONENTS common segmentation sample_consensus filters)
add_executable(bench_planes_peers bench_planes_peers.cpp)
target_link_libraries(bench_planes_peers PRIVATE pcan_segmentation pcan_simulation pcan_spatial pcan_io pcl_common
                      pcl_segmentation pcl_sample_consensus Open3D::Open3D pcan_build_flags)
target_include_directories(bench_planes_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(bench_planes_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# peer_round_trip: our PCD files read back by PCL and Open3D, value for value (issue 17). A ctest
# when the tests are built too; `build-bench/bin/peer_round_trip` otherwise.
find_package(GTest REQUIRED)
add_executable(peer_round_trip peer_round_trip.cpp)
target_link_libraries(peer_round_trip PRIVATE pcan_io pcan_annotation pcl_common pcl_io Open3D::Open3D
                      GTest::gtest_main pcan_build_flags)
target_include_directories(peer_round_trip SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(peer_round_trip PRIVATE PCAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
if(PCAN_BUILD_TESTS)
  add_test(NAME peer_round_trip COMMAND peer_round_trip)
endif()
