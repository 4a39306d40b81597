# libgeom: geometry core. Depends on no other tactile library.
# One concept per file: every src/*.cpp is part of the library.
file(GLOB TACTILE_GEOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_geom ${TACTILE_GEOM_SOURCES})
add_library(tactile::geom ALIAS tactile_geom)
target_include_directories(tactile_geom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
tactile_warnings(tactile_geom)
# Public headers expose Eigen only; Embree, assimp, OpenCASCADE, libpng and AGG stay in src/.
target_link_libraries(tactile_geom
  PUBLIC Eigen3::Eigen
  PRIVATE embree assimp::assimp TBB::tbb
          TKernel TKMath TKG3d TKGeomBase TKBRep TKTopAlgo TKGeomAlgo
          TKXSBase TKIGES TKSTEP TKSTEPBase TKShHealing)
target_include_directories(tactile_geom SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# Raster figures: PNG files through libpng (src/png_io.cpp), drawing through Anti-Grain
# Geometry, a static library (src/raster_draw.cpp); both private.
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(AGG REQUIRED IMPORTED_TARGET libagg)
target_link_libraries(tactile_geom PRIVATE PNG::PNG PkgConfig::AGG)
