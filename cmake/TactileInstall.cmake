# Install rules and the CMake package (doc/build.md, "Install and use from CMake").
#   cmake --install build --prefix P
#   find_package(tactile CONFIG REQUIRED COMPONENTS geom eval)  ->  tactile::geom, tactile::eval
# Components: geom, eval, sense always; rl, classify with TACTILE_WITH_ML. Install
# components (CPack packages): core (programs, docs), dev (headers, static libraries, CMake
# package), ml (tactile-ml), and one per optional part module (cad, ros, pcl, freenect).
include(CMakePackageConfigHelpers)
tactile_wire_parts()

set(TACTILE_EXPORTED_COMPONENTS geom eval sense)
if(TARGET tactile_rl)
  list(APPEND TACTILE_EXPORTED_COMPONENTS rl classify)
endif()
set(TACTILE_EXPORTED_TARGETS)
foreach(component ${TACTILE_EXPORTED_COMPONENTS})
  list(APPEND TACTILE_EXPORTED_TARGETS tactile_${component})
endforeach()

install(TARGETS ${TACTILE_EXPORTED_TARGETS} EXPORT tactileTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(component ${TACTILE_EXPORTED_COMPONENTS})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib${component}/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
endforeach()

set(TACTILE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tactile)
install(EXPORT tactileTargets NAMESPACE tactile:: DESTINATION ${TACTILE_CMAKE_DIR}
        COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tactileConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/tactileConfig.cmake
                              INSTALL_DESTINATION ${TACTILE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tactileConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tactileConfig.cmake
              ${PROJECT_BINARY_DIR}/tactileConfigVersion.cmake
        DESTINATION ${TACTILE_CMAKE_DIR} COMPONENT dev)

install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT core)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/doc/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/doc
        COMPONENT core)
