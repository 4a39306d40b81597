# tactile_add_gtest(NAME SOURCES... LIBS ...): one GoogleTest binary, registered with
# ctest suite by suite (NAME-without-_tests.Suite, listed after each build by
# gtest_suites.cmake): a failure names its suite, and the output its test.
set(TACTILE_GTEST_SUITES ${CMAKE_CURRENT_LIST_DIR}/gtest_suites.cmake)
set(TACTILE_GTEST_RUNNER ${CMAKE_CURRENT_LIST_DIR}/run_gtest_suite.cmake)
function(tactile_add_gtest name)
  # LABEL: one ctest label (default "unit").
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  tactile_warnings(${name})
  tactile_uses_parts(${name})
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
  string(REGEX REPLACE "_tests$" "" prefix ${name})
  # Sanitizer builds: the tests' environment (TactileSanitizers.cmake), "|"-separated.
  string(JOIN "|" test_env ${TACTILE_SANITIZER_TEST_ENV})
  set(suites ${CMAKE_CURRENT_BINARY_DIR}/${name}_suites.cmake)
  # Listing the tests is not a test run: no leak report (sanitizer builds) may fail the build.
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> -DOUT=${suites} -DPREFIX=${prefix}
            -DLABEL=${label} -DRUNNER=${TACTILE_GTEST_RUNNER}
            -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -DTEST_ENV=${test_env}
            -P ${TACTILE_GTEST_SUITES}
    BYPRODUCTS ${suites}
    VERBATIM)
  # A change to the lister relinks the binary, which reruns it.
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${TACTILE_GTEST_SUITES})
  set(include ${CMAKE_CURRENT_BINARY_DIR}/${name}_include.cmake)
  file(WRITE ${include}
    "if(EXISTS \"${suites}\")\n  include(\"${suites}\")\nelse()\n"
    "  add_test(${name}_NOT_BUILT ${name}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include})
endfunction()
