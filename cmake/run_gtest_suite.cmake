# One ctest test: the GoogleTest binary EXE with --gtest_filter=FILTER, its output echoed.
# Fails when the binary does; when every selected test skipped (e.g. an oracle tool is
# absent) it prints the marker that the test's SKIP_REGULAR_EXPRESSION turns into ctest's
# "Skipped" — only after a zero exit, so a skip can never hide a failure.
execute_process(COMMAND "${EXE}" "--gtest_filter=${FILTER}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out ECHO_OUTPUT_VARIABLE ECHO_ERROR_VARIABLE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FILTER}: exit status ${rc}")
endif()
if(out MATCHES "\\[  PASSED  \\] 0 tests\\." AND out MATCHES "\\[  SKIPPED \\]")
  message("tactile-gtest: every test of the suite skipped")
endif()
