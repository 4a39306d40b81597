# libeval: metrology on meshes and clouds. Depends on libgeom only.
# PCL and OpenCV stay inside src/*.cpp (public headers: Eigen + libgeom). CGAL serves
# only as an independent reference in tests (tests/eval/cgal_hausdorff.cpp).
file(GLOB TACTILE_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_eval ${TACTILE_EVAL_SOURCES})
add_library(tactile::eval ALIAS tactile_eval)
set_target_properties(tactile_eval PROPERTIES EXPORT_NAME eval POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_eval)
target_link_libraries(tactile_eval
  PUBLIC tactile::geom
  PRIVATE TBB::tbb ${OpenCV_LIBS} ${PCL_LIBRARIES})
target_include_directories(tactile_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(tactile_eval PRIVATE ${PCL_DEFINITIONS})
