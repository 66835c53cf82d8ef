# System packages only (scripts/setup installs them); nothing is downloaded while configuring.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # PNG snapshots (io/image)
find_package(pugixml REQUIRED)  # the XML section of E57 files (io/e57)
# Shape detection (src/segmentation); header-only. Found here, at the top, so that its CMake modules
# (CGAL_TBB_support, used by the peer benchmarks) are on the module path everywhere.
find_package(CGAL REQUIRED)
if(PCAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PCAN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(PCAN_BUILD_GUI)
  # Only pcan_gui and the application link Qt (Debian's qt6-base-dev holds all four).
  find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets Test)
endif()
