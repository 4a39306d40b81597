cmake_minimum_required(VERSION 3.18)
# C is enabled too: later parts pull PCL, whose VTK::mpi target needs MPI::MPI_C.
project(tactile VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TACTILE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TACTILE_BUILD_BENCH "Build apps/bench (Google Benchmark)" ON)
option(TACTILE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(TACTILE_SANITIZE "Build with AddressSanitizer + UBSan" OFF)

# ccache, when present, makes rebuilds in several worktrees cheap (set CCACHE_BASEDIR to
# the folder above them so that absolute paths do not defeat the cache).
find_program(TACTILE_CCACHE ccache)
if(TACTILE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TACTILE_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(TactileWarnings)
include(TactileSanitizers)
include(TactileTesting)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenCASCADE REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# libeval
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search features registration octree segmentation filters sample_consensus)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# libsense: ROS 1 bags. Its config pulls in pluginlib and ament_cmake_core, which run a
# python3 that must have `ament_package`: Debian's, not the first one on PATH.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 with ament_package")
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 with ament_package")
endif()
find_package(rosbag_storage REQUIRED)
find_package(roscpp_serialization REQUIRED)  # ros::Header, ros::Time of the messages

# librl and libclassify: LibTorch (Debian's libtorch-dev). Its CMake config adds flags
# only to the targets that link ${TORCH_LIBRARIES}, which stay in those two libraries.
find_package(Torch REQUIRED)
# libsense: magnetometer calibration (Ceres stays inside libsense/src/magnetometer_calibration.cpp)
find_package(Ceres 2 REQUIRED)

add_subdirectory(libgeom)
add_subdirectory(libeval)
add_subdirectory(libsense)
foreach(lib librl libclassify)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()
add_subdirectory(apps)

if(TACTILE_BUILD_TESTS OR TACTILE_FUZZ)
  enable_testing()
  add_subdirectory(tests)
  if(TACTILE_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/examples/CMakeLists.txt)
    add_subdirectory(examples)  # numbered examples, built and run by ctest (label example)
  endif()
endif()
