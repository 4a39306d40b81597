# libsense: sensors, kinematics, Kinect and the simulators. Depends on libgeom only.
# The core (every src/*.cpp but those below) needs Eigen, TBB, nlohmann-json (and libtiff
# for TIFF depth images, when found).
# The heavy parts are modules loaded on demand (sense_parts.cpp forwards to them):
#   ros      bag_*.cpp            rosbag_storage, the message headers
#   pcl      cloud_roi.cpp        PCL (Kinect region of interest)
#   freenect kinect_capture.cpp   libfreenect (live capture)
# and Ceres (magnetometer_calibration.cpp) is linked in when TACTILE_WITH_CERES is on.
file(GLOB TACTILE_SENSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB TACTILE_SENSE_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bag_*.cpp)
list(APPEND TACTILE_SENSE_ROS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/ros_part_entry.cpp)
set(TACTILE_SENSE_PCL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cloud_roi.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/pcl_part_entry.cpp)
set(TACTILE_SENSE_FREENECT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/kinect_capture.cpp
                                   ${CMAKE_CURRENT_SOURCE_DIR}/src/freenect_part_entry.cpp)
set(TACTILE_SENSE_CERES_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/magnetometer_calibration.cpp)
set(TACTILE_SENSE_NO_CERES_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/magnetometer_calibration_unavailable.cpp)
list(REMOVE_ITEM TACTILE_SENSE_SOURCES ${TACTILE_SENSE_ROS_SOURCES} ${TACTILE_SENSE_PCL_SOURCES}
     ${TACTILE_SENSE_FREENECT_SOURCES} ${TACTILE_SENSE_CERES_SOURCES}
     ${TACTILE_SENSE_NO_CERES_SOURCES})
if(TACTILE_WITH_CERES)
  list(APPEND TACTILE_SENSE_SOURCES ${TACTILE_SENSE_CERES_SOURCES})
else()
  list(APPEND TACTILE_SENSE_SOURCES ${TACTILE_SENSE_NO_CERES_SOURCES})
endif()

add_library(tactile_sense ${TACTILE_SENSE_SOURCES})
add_library(tactile::sense ALIAS tactile_sense)
set_target_properties(tactile_sense PROPERTIES EXPORT_NAME sense POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_sense PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_sense)
target_link_libraries(tactile_sense PUBLIC tactile::geom
                                    PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
if(TACTILE_WITH_CERES)
  target_link_libraries(tactile_sense PRIVATE Ceres::ceres)
endif()
# Depth images: PNG through libgeom, TIFF through libtiff when it was found (without it,
# depth_image_io.cpp refuses TIFF files with a one-line error).
if(TIFF_FOUND)
  target_link_libraries(tactile_sense PRIVATE TIFF::TIFF)
  target_compile_definitions(tactile_sense PRIVATE TACTILE_HAVE_TIFF=1)
endif()

if(TACTILE_WITH_ROS)
  # Salvaging a cut bag (src/bag_salvage.cpp) decompresses its chunks itself: bz2 and roslz4.
  find_package(BZip2 REQUIRED)
  find_package(roslz4 REQUIRED)
  tactile_add_part(ros COMPONENT ros
    SOURCES ${TACTILE_SENSE_ROS_SOURCES}
    LIBS tactile_sense ${rosbag_storage_LIBRARIES} ${roscpp_serialization_LIBRARIES}
         BZip2::BZip2 ${roslz4_LIBRARIES}
    INCLUDES ${rosbag_storage_INCLUDE_DIRS} ${roscpp_serialization_INCLUDE_DIRS}
             ${roslz4_INCLUDE_DIRS})
endif()
if(TACTILE_WITH_PCL)
  tactile_add_part(pcl COMPONENT pcl
    SOURCES ${TACTILE_SENSE_PCL_SOURCES}
    LIBS tactile_sense ${PCL_LIBRARIES}
    INCLUDES ${PCL_INCLUDE_DIRS})
  target_compile_definitions(tactile_part_pcl PRIVATE ${PCL_DEFINITIONS})
endif()
if(TACTILE_WITH_FREENECT)
  tactile_add_part(freenect COMPONENT freenect
    SOURCES ${TACTILE_SENSE_FREENECT_SOURCES}
    LIBS tactile_sense PkgConfig::FREENECT)
endif()
