# libros: live ROS 1 nodes (TACTILE_WITH_ROS; doc/ros.md). The simulated robot, the sensing
# node, the probing node, the pressure node (with TACTILE_WITH_ML) and a bag recorder, each
# a small program on the shared code in src/. roscpp stays inside these programs: the libraries and `tactile` never link it
# (`tactile ros session` starts the nodes as child processes).
find_package(roscpp REQUIRED)
add_library(tactile_ros STATIC src/ros_common.cpp src/stream_gate.cpp src/stream_gaps.cpp
                               src/master_watch.cpp)
tactile_warnings(tactile_ros)
target_include_directories(tactile_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(tactile_ros SYSTEM PUBLIC ${roscpp_INCLUDE_DIRS}
                                                     ${rosbag_storage_INCLUDE_DIRS})
target_link_libraries(tactile_ros PUBLIC tactile::sense tactile::eval tactile::geom ${roscpp_LIBRARIES}
                                         ${rosbag_storage_LIBRARIES} CLI11::CLI11
                                         nlohmann_json::nlohmann_json Threads::Threads)
foreach(node sim_robot sensing_node probing_node bag_recorder)
  set(target tactile_${node})
  add_executable(${target} src/${node}.cpp)
  tactile_warnings(${target})
  target_link_libraries(${target} PRIVATE tactile_ros)
  tactile_uses_parts(${target})
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ros)
endforeach()
# The pressure node runs librl's controllers (a saved policy on its Eigen path) and the
# sliding node libclassify's texture stream: only with the ML part. It includes no LibTorch header (librl's public headers are Eigen only).
if(TACTILE_WITH_ML)
  add_executable(tactile_pressure_node src/pressure_node.cpp)
  tactile_warnings(tactile_pressure_node)
  target_link_libraries(tactile_pressure_node PRIVATE tactile_ros tactile_rl)
  tactile_uses_parts(tactile_pressure_node)
  install(TARGETS tactile_pressure_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ros)
  # The sliding node streams frames through libclassify's TextureStream (LibTorch stays in
  # libclassify's sources) and reads librl's adjusted-trajectory format.
  add_executable(tactile_sliding_node src/sliding_node.cpp)
  tactile_warnings(tactile_sliding_node)
  target_link_libraries(tactile_sliding_node PRIVATE tactile_ros tactile_classify tactile_rl)
  tactile_uses_parts(tactile_sliding_node)
  install(TARGETS tactile_sliding_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ros)
endif()
