# libsense: sensors, kinematics, Kinect and the simulators. Depends on libgeom only.
# Heavy third-party headers (rosbag storage, Ceres, libtiff, libfreenect) stay inside one
# src/*.cpp each; public headers expose Eigen and libgeom types only.
file(GLOB TACTILE_SENSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_sense ${TACTILE_SENSE_SOURCES})
add_library(tactile::sense ALIAS tactile_sense)
target_include_directories(tactile_sense PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
tactile_warnings(tactile_sense)
target_link_libraries(tactile_sense PUBLIC tactile::geom PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
# ROS 1 bags (src/bag_*.cpp): rosbag storage and the message headers, private to libsense.
target_include_directories(tactile_sense SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                                                        ${roscpp_serialization_INCLUDE_DIRS})
target_link_libraries(tactile_sense PRIVATE ${rosbag_storage_LIBRARIES}
                                            ${roscpp_serialization_LIBRARIES})
# Ceres: magnetometer ellipsoid fit (src/magnetometer_calibration.cpp only).
target_link_libraries(tactile_sense PRIVATE Ceres::ceres)
# Kinect: libtiff (depth images, depth_image_io.cpp; PNG through libgeom), PCL (region of
# interest, cloud_roi.cpp) and libfreenect (live capture, kinect_capture.cpp), all private.
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)
target_link_libraries(tactile_sense PRIVATE TIFF::TIFF ${PCL_LIBRARIES} PkgConfig::FREENECT)
target_include_directories(tactile_sense SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tactile_sense PRIVATE ${PCL_DEFINITIONS})
