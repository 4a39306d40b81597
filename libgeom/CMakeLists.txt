# libgeom: geometry core. Depends on no other tactile library.
# One concept per file: every src/*.cpp is part of the library, except the sources of the
# "cad" part (OpenCASCADE), which become the module libtactile_part_cad.so.
file(GLOB TACTILE_GEOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(TACTILE_GEOM_CAD_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cad_export.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/src/cad_part_entry.cpp)
list(REMOVE_ITEM TACTILE_GEOM_SOURCES ${TACTILE_GEOM_CAD_SOURCES})
add_library(tactile_geom ${TACTILE_GEOM_SOURCES})
add_library(tactile::geom ALIAS tactile_geom)
set_target_properties(tactile_geom PROPERTIES EXPORT_NAME geom POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_geom PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_geom)
# Public headers expose Eigen only; Embree, assimp, libpng and AGG stay in src/.
# Raster figures: PNG files through libpng (src/png_io.cpp), drawing through Anti-Grain
# Geometry, a static library (src/raster_draw.cpp); both private.
target_link_libraries(tactile_geom
  PUBLIC Eigen3::Eigen
  PRIVATE embree assimp::assimp TBB::tbb PNG::PNG PkgConfig::AGG ${CMAKE_DL_LIBS})
target_compile_definitions(tactile_geom PRIVATE
  TACTILE_PARTS_BUILT="${TACTILE_PARTS_BUILT}"
  TACTILE_PART_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/tactile"
  TACTILE_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

if(TACTILE_WITH_CAD)
  tactile_add_part(cad COMPONENT cad
    SOURCES ${TACTILE_GEOM_CAD_SOURCES}
    LIBS tactile_geom TKernel TKMath TKG3d TKGeomBase TKBRep TKTopAlgo TKGeomAlgo
         TKXSBase TKIGES TKSTEP TKSTEPBase TKShHealing
    INCLUDES ${OpenCASCADE_INCLUDE_DIR})
endif()

# AGG's scan converter shifts negative coordinates left (agg_rasterizer_scanline_aa.h), which
# UBSan reports; it is third-party header code, instantiated in raster_draw.cpp only.
if(TACTILE_SANITIZE)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/raster_draw.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize=shift)
endif()
