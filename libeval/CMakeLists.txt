# libeval: metrology on meshes and clouds. Depends on libgeom only.
# No PCL: FPFH + RANSAC (fpfh.cpp, ransac_prerejective.cpp) and the PCD decoder
# (pcd_io.cpp) are our own. OpenCV stays inside heatmap.cpp (public headers: Eigen +
# libgeom). CGAL and PCL serve only as independent references in tests (tests/eval/).
find_package(liblzf REQUIRED CONFIG)  # binary_compressed PCD (Debian liblzf-dev)
file(GLOB TACTILE_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_eval ${TACTILE_EVAL_SOURCES})
add_library(tactile::eval ALIAS tactile_eval)
target_include_directories(tactile_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
tactile_warnings(tactile_eval)
target_link_libraries(tactile_eval
  PUBLIC tactile::geom
  PRIVATE TBB::tbb liblzf::liblzf ${OpenCV_LIBS})
target_include_directories(tactile_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
