# tactile_add_gtest(NAME SOURCES... LIBS ...): one GoogleTest binary, registered with
# ctest test by test (gtest_discover_tests) so that failures name the behaviour.
include(GoogleTest OPTIONAL)
function(tactile_add_gtest name)
  # LABEL: one ctest label (default "unit"); gtest_discover_tests cannot carry a list.
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  tactile_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TACTILE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TACTILE_TESTDATA_DIR="${CMAKE_SOURCE_DIR}/testdata"
    TACTILE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    TACTILE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(label unit)
  if(ARG_LABEL)
    set(label ${ARG_LABEL})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()
