# libeval: metrology on meshes and clouds. Depends on libgeom only.
# PCL stays inside src/*.cpp (public headers: Eigen + libgeom); heat-map PNGs are drawn
# with libgeom's raster layer. CGAL serves
# only as an independent reference in tests (tests/eval/cgal_hausdorff.cpp).
file(GLOB TACTILE_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_eval ${TACTILE_EVAL_SOURCES})
add_library(tactile::eval ALIAS tactile_eval)
target_include_directories(tactile_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
tactile_warnings(tactile_eval)
target_link_libraries(tactile_eval
  PUBLIC tactile::geom
  PRIVATE TBB::tbb ${PCL_LIBRARIES})
target_include_directories(tactile_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tactile_eval PRIVATE ${PCL_DEFINITIONS})
