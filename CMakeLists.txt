cmake_minimum_required(VERSION 3.18)
# C is enabled too: PCL's VTK::mpi target needs MPI::MPI_C when the PCL part is on.
project(tactile VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

# Parts of the build (DESIGN.md, doc/build.md). The core (all of these OFF) is libgeom,
# libeval, libsense and `tactile` on Eigen, Embree, TBB, assimp, CLI11, nlohmann-json,
# libpng, AGG (static: figures) and liblzf (PCD files without PCL) alone. Each heavy part is
# either a module loaded on demand (libtactile_part_NAME.so, tactile/geom/optional_part.hpp)
# or an executable of its own (tactile-ml), so that programs map only the libraries their
# commands use.
option(TACTILE_WITH_ML "LibTorch: librl, libclassify and tactile-ml (rl, texture, pipeline)" ON)
option(TACTILE_WITH_ROS "ROS 1 bags: recordings and point clouds (rosbag_storage)" ON)
option(TACTILE_WITH_PCL "PCL: the Kinect cloud filters (plane, clusters, outliers)" ON)
option(TACTILE_WITH_FREENECT "libfreenect: live Kinect v1 capture" ON)
option(TACTILE_WITH_CAD "OpenCASCADE: IGES and STEP export and import" ON)
option(TACTILE_WITH_CERES "Ceres: magnetometer ellipsoid calibration" ON)
option(TACTILE_BUILD_TESTS "Build the GoogleTest suites, CLI tests and examples" ON)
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
include(TactileParts)

# Programs record only the shared libraries they really use (Debian's linker keeps every
# library named on the command line otherwise): `tactile` then maps no Ceres, no ROS.
add_link_options(LINKER:--as-needed)

# The core.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
# Figures: Anti-Grain Geometry (static, header-heavy) draws them, libpng writes them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(AGG REQUIRED IMPORTED_TARGET libagg)
# Depth images in TIFF (libsense), when libtiff is there; the core needs none.
find_package(TIFF QUIET)
find_package(liblzf REQUIRED CONFIG)  # binary_compressed PCD, decoded by libeval itself
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# The optional parts.
if(TACTILE_WITH_CAD)
  find_package(OpenCASCADE REQUIRED)
endif()
if(TACTILE_WITH_PCL)
  find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters sample_consensus
                                            segmentation features registration)
endif()
if(TACTILE_WITH_ROS)
  # rosbag_storage's config pulls in pluginlib and ament_cmake_core, which run a python3
  # that must have `ament_package`: Debian's, not the first one on PATH.
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 with ament_package")
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 with ament_package")
  endif()
  find_package(rosbag_storage REQUIRED)
  find_package(roscpp_serialization REQUIRED)  # ros::Header, ros::Time of the messages
endif()
if(TACTILE_WITH_FREENECT)
  pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)
endif()
if(TACTILE_WITH_CERES)
  find_package(Ceres 2 REQUIRED)
endif()
if(TACTILE_WITH_ML)
  # LibTorch (Debian's libtorch-dev). Its CMake config adds flags only to the targets that
  # link ${TORCH_LIBRARIES}, which stay in librl and libclassify.
  find_package(Torch REQUIRED)
endif()

# mimalloc as the allocator of the `tactile` executable (apps/tactile/allocator.hpp): on by
# default where Debian's libmimalloc-dev is installed; never with the sanitizers or the
# fuzzers, which bring their own allocator.
find_package(mimalloc 2 CONFIG QUIET)
if(mimalloc_FOUND AND NOT TACTILE_SANITIZE AND NOT TACTILE_FUZZ)
  set(TACTILE_MIMALLOC_DEFAULT ON)
else()
  set(TACTILE_MIMALLOC_DEFAULT OFF)
endif()
option(TACTILE_WITH_MIMALLOC "mimalloc with huge pages as the allocator of tactile"
       ${TACTILE_MIMALLOC_DEFAULT})
if(TACTILE_WITH_MIMALLOC)
  if(TACTILE_SANITIZE)
    message(FATAL_ERROR "TACTILE_WITH_MIMALLOC and TACTILE_SANITIZE exclude each other")
  endif()
  find_package(mimalloc 2 CONFIG REQUIRED)
endif()

add_subdirectory(libgeom)
add_subdirectory(libeval)
add_subdirectory(libsense)
if(TACTILE_WITH_ROS)
  add_subdirectory(libros)  # live ROS nodes (roscpp), doc/ros.md
endif()
if(TACTILE_WITH_ML)
  add_subdirectory(librl)
  add_subdirectory(libclassify)
endif()
add_subdirectory(apps)

# Python bindings (python/): on by default when Debian's pybind11-dev is found, built for
# Debian's own interpreter. Python3 is looked up with its headers before pybind11 (the ROS
# packages' lookup above finds the interpreter only).
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 of the bindings")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
option(TACTILE_WITH_PYTHON "Build the tactile Python module (pybind11)" ${pybind11_FOUND})
if(TACTILE_WITH_PYTHON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

if(TACTILE_BUILD_TESTS OR TACTILE_FUZZ)
  enable_testing()
  add_subdirectory(tests)
  if(TACTILE_BUILD_TESTS)
    add_subdirectory(examples)  # numbered examples, built and run by ctest (label example)
  endif()
endif()

include(TactileInstall)
include(TactilePackaging)

message(STATUS "tactile ${PROJECT_VERSION} parts: core (libgeom, libeval, libsense, tactile)")
foreach(part ML ROS PCL FREENECT CAD CERES PYTHON MIMALLOC)
  if(TACTILE_WITH_${part})
    message(STATUS "  TACTILE_WITH_${part}: ON")
  else()
    message(STATUS "  TACTILE_WITH_${part}: OFF")
  endif()
endforeach()
