# -DTACTILE_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every target.
if(TACTILE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte-aligned malloc under __SANITIZE_ADDRESS__ and
  # switches to its own offset allocations. Debian's PCL, built without ASan, uses plain
  # malloc, so a pcl::FPFHEstimation freed in our code went through the wrong free (found
  # by eval.Fpfh in CI). Keep the allocator of the libraries we link against.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # The environment of every ctest test of this build (GoogleTest suites through
  # gtest_suites.cmake, CLI scripts through tests/CMakeLists.txt): leaks reported, the
  # third-party process-lifetime allocations of lsan.supp suppressed, UBSan with stacks.
  set(TACTILE_SANITIZER_TEST_ENV
      "ASAN_OPTIONS=detect_leaks=1"
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/lsan.supp"
      "UBSAN_OPTIONS=print_stacktrace=1")
  # Python itself is not instrumented: the ASan runtime has to be loaded before the
  # interpreter, and with it libstdc++, which the interpreter does not link (else ASan's
  # __cxa_throw interceptor finds no real __cxa_throw and aborts at the module's first C++
  # exception). CPython's deliberate exit-time leaks are not ours to report.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE TACTILE_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE TACTILE_CXX_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TACTILE_SANITIZER_PYTHON_ENV
      "LD_PRELOAD=${TACTILE_ASAN_RUNTIME}:${TACTILE_CXX_RUNTIME}"
      "ASAN_OPTIONS=detect_leaks=0"
      "UBSAN_OPTIONS=print_stacktrace=1")
endif()
