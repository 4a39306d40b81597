# The `tactile` Python package: python/tactile/*.py(i) around the compiled extension
# tactile._tactile (pybind11), thin bindings over the libraries' public headers.
# Build tree: PYTHONPATH=<build>/python. Installed into
# <prefix>/${TACTILE_PYTHON_INSTALL_DIR}/tactile (Debian: /usr/lib/python3/dist-packages).
if(NOT pybind11_FOUND)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

# The static tactile libraries (built position-independent) go into a shared module.
file(GLOB TACTILE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (nothing to gain for four binding files, and its link warns).
pybind11_add_module(tactile_python MODULE NO_EXTRAS ${TACTILE_PYTHON_SOURCES})
tactile_warnings(tactile_python)
target_link_libraries(tactile_python PRIVATE tactile::geom tactile::eval tactile::sense)
tactile_uses_parts(tactile_python)
set(TACTILE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/tactile)
set_target_properties(tactile_python PROPERTIES OUTPUT_NAME _tactile
                      LIBRARY_OUTPUT_DIRECTORY ${TACTILE_PYTHON_PACKAGE_DIR})

# The pure-Python parts of the package, copied next to the extension.
file(GLOB TACTILE_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tactile/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/tactile/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/tactile/py.typed)
set(TACTILE_PYTHON_COPIES)
foreach(file ${TACTILE_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${TACTILE_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file}
                             ${TACTILE_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file})
  list(APPEND TACTILE_PYTHON_COPIES ${TACTILE_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(tactile_python_files ALL DEPENDS ${TACTILE_PYTHON_COPIES})
add_dependencies(tactile_python tactile_python_files)

set(TACTILE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the tactile package, relative to the prefix")
install(TARGETS tactile_python LIBRARY DESTINATION ${TACTILE_PYTHON_INSTALL_DIR}/tactile
        COMPONENT python)
install(FILES ${TACTILE_PYTHON_FILES} DESTINATION ${TACTILE_PYTHON_INSTALL_DIR}/tactile
        COMPONENT python)

# tests/python/test_*.py, one ctest each (python.<file>), through Debian's interpreter with
# the build tree on PYTHONPATH. Exit code 77 (no pytest or NumPy) is a skip.
# Under TACTILE_SANITIZE the uninstrumented interpreter needs the ASan runtime preloaded.
function(tactile_python_sanitizer_env test)
  if(TACTILE_SANITIZER_PYTHON_ENV)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT ${TACTILE_SANITIZER_PYTHON_ENV})
  endif()
endfunction()

if(TACTILE_BUILD_TESTS)
  enable_testing()
  file(GLOB TACTILE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test ${TACTILE_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/python/run_pytest.py ${test})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python TIMEOUT 300 SKIP_RETURN_CODE 77
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TACTILE_PART_PATH=${TACTILE_PART_OUTPUT_DIR};TACTILE_CLI=$<TARGET_FILE:tactile>;TACTILE_TESTDATA=${CMAKE_SOURCE_DIR}/testdata")
    tactile_python_sanitizer_env(python.${name})
  endforeach()
  # examples/python/NN_*.py run as they are documented (doc/python.md).
  file(GLOB TACTILE_PYTHON_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/python/*.py)
  foreach(example ${TACTILE_PYTHON_EXAMPLES})
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME example.python.${name} COMMAND /usr/bin/python3 ${example})
    set_tests_properties(example.python.${name} PROPERTIES
      LABELS "python;example" TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TACTILE_PART_PATH=${TACTILE_PART_OUTPUT_DIR}")
    tactile_python_sanitizer_env(example.python.${name})
  endforeach()
endif()
