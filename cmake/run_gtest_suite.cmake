# One ctest test: the GoogleTest binary EXE with --gtest_filter=FILTER, its output echoed.
# Fails when the binary does; when every selected test skipped (e.g. an oracle tool is
# absent) it prints the marker that the test's SKIP_REGULAR_EXPRESSION turns into ctest's
# "Skipped" — only after a zero exit, so a skip can never hide a failure. When only some
# tests skipped, the suite passes and each skipped test is named on a line
# "tactile-gtest: skipped Suite.Test", which scripts/check-skips.sh reads from ctest's JUnit.
execute_process(COMMAND "${EXE}" "--gtest_filter=${FILTER}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out ECHO_OUTPUT_VARIABLE ECHO_ERROR_VARIABLE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FILTER}: exit status ${rc}")
endif()
if(out MATCHES "\\[  PASSED  \\] 0 tests\\." AND out MATCHES "\\[  SKIPPED \\]")
  message("tactile-gtest: every test of the suite skipped")
elseif(out MATCHES "\\[  SKIPPED \\]")
  string(REGEX MATCHALL "\\[  SKIPPED \\] [A-Za-z0-9_/]+\\.[A-Za-z0-9_/]+" lines "${out}")
  set(names "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^\\[  SKIPPED \\] " "" name "${line}")
    list(APPEND names "${name}")
  endforeach()
  list(REMOVE_DUPLICATES names)
  foreach(name IN LISTS names)
    message("tactile-gtest: skipped ${name}")
  endforeach()
endif()
