# libeval: metrology on meshes and clouds. Depends on libgeom only.
# No PCL: FPFH + RANSAC (fpfh.cpp, ransac_prerejective.cpp) and the PCD decoder
# (pcd_io.cpp) are our own; heat-map PNGs are drawn with libgeom's raster layer (public
# headers: Eigen + libgeom). CGAL and PCL serve only as independent references in tests.
file(GLOB TACTILE_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_eval ${TACTILE_EVAL_SOURCES})
add_library(tactile::eval ALIAS tactile_eval)
set_target_properties(tactile_eval PROPERTIES EXPORT_NAME eval POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_eval)
target_link_libraries(tactile_eval
  PUBLIC tactile::geom
  PRIVATE TBB::tbb liblzf::liblzf)
