# -DTACTILE_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every target.
if(TACTILE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # The environment of every ctest test of this build (GoogleTest suites through
  # gtest_suites.cmake, CLI scripts through tests/CMakeLists.txt): leaks reported, the
  # third-party process-lifetime allocations of lsan.supp suppressed, UBSan with stacks.
  set(TACTILE_SANITIZER_TEST_ENV
      "ASAN_OPTIONS=detect_leaks=1"
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/lsan.supp"
      "UBSAN_OPTIONS=print_stacktrace=1")
endif()
