# Debian packages with CPack (doc/build.md, "Debian packages"):
#   cd build && cpack -G DEB
# gives tactile-core (tactile, docs), tactile-dev (headers, static libraries, CMake
# package), tactile-ml (tactile-ml) and one package per optional part module (tactile-cad,
# tactile-ros, tactile-pcl, tactile-freenect). The run-time Depends of the programs and
# modules come from dpkg-shlibdeps, so they name Debian's own library packages; tactile-dev
# names the -dev packages its static libraries need at link time.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tactile)
set(CPACK_PACKAGE_VENDOR "tactile developers")
set(CPACK_PACKAGE_CONTACT "tactile developers <tactile@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Blind tactile perception and metrology toolkit")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)

set(tactile_core_dep "tactile-core (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_CORE_PACKAGE_NAME tactile-core)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME tactile-dev)
set(dev_depends "${tactile_core_dep}, libeigen3-dev, libembree-dev, libassimp-dev, libtbb-dev,"
                " libpng-dev, libagg-dev, liblzf-dev, nlohmann-json3-dev")
string(CONCAT dev_depends ${dev_depends})
if(TACTILE_WITH_CERES)
  string(APPEND dev_depends ", libceres-dev")
endif()
if(TACTILE_WITH_ML)
  string(APPEND dev_depends ", libtorch-dev")
endif()
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS ${dev_depends})
set(CPACK_DEBIAN_ML_PACKAGE_NAME tactile-ml)
set(CPACK_DEBIAN_ML_PACKAGE_DEPENDS ${tactile_core_dep})

set(CPACK_COMPONENTS_ALL core dev)
if(TACTILE_WITH_ML)
  list(APPEND CPACK_COMPONENTS_ALL ml)
endif()
foreach(part CAD ROS PCL FREENECT)
  if(TACTILE_WITH_${part})
    string(TOLOWER ${part} lower)
    list(APPEND CPACK_COMPONENTS_ALL ${lower})
    set(CPACK_DEBIAN_${part}_PACKAGE_NAME tactile-${lower})
    set(CPACK_DEBIAN_${part}_PACKAGE_DEPENDS ${tactile_core_dep})
  endif()
endforeach()
if(TARGET tactile_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-tactile)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3-numpy")
endif()
include(CPack)
