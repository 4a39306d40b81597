# Run after a GoogleTest binary is built (tactile_add_gtest's POST_BUILD step): lists its
# tests and writes OUT, a ctest file with one test per suite (PREFIX.Suite), each run
# through run_gtest_suite.cmake. Why per suite and not per test: every process of a
# binary linked with LibTorch, PCL or ROS pays 0.5-1.1 s of CPU to start, which test by
# test was half the suite's CPU time on 2 cores.
# Inputs: EXE, OUT, PREFIX, LABEL, RUNNER, WORKDIR, TEST_ENV (the tests' environment,
# "|"-separated VAR=VALUE entries; empty but in sanitizer builds). The "learning" suites
# (a minute or more each) get a high COST so that a fresh build's ctest -j starts them first.
execute_process(COMMAND "${EXE}" --gtest_list_tests
                OUTPUT_VARIABLE listing RESULT_VARIABLE rc TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --gtest_list_tests failed (${rc})")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([A-Za-z_][A-Za-z0-9_/]*)\\.")
    list(APPEND suites "${CMAKE_MATCH_1}")
  endif()
endforeach()
list(REMOVE_DUPLICATES suites)
set(cost 1)
if(LABEL STREQUAL "learning")
  set(cost 1000)
endif()
set(environment "")
if(TEST_ENV)
  string(REPLACE "|" ";" env "${TEST_ENV}")
  set(environment "ENVIRONMENT [=[${env}]=] ")
endif()
set(content "")
foreach(suite IN LISTS suites)
  string(REPLACE "/" "_" name "${suite}")
  string(APPEND content
    "add_test([=[${PREFIX}.${name}]=] \"${CMAKE_COMMAND}\" \"-DEXE=${EXE}\" "
    "[=[-DFILTER=${suite}.*]=] -P \"${RUNNER}\")\n"
    "set_tests_properties([=[${PREFIX}.${name}]=] PROPERTIES LABELS ${LABEL} "
    "WORKING_DIRECTORY \"${WORKDIR}\" COST ${cost} ${environment}"
    "SKIP_REGULAR_EXPRESSION [=[tactile-gtest: every test of the suite skipped]=])\n")
endforeach()
file(WRITE "${OUT}.tmp" "${content}")
file(RENAME "${OUT}.tmp" "${OUT}")
