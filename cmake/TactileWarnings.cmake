# Warnings for our own targets only (third-party headers are included as SYSTEM).
# -Wshadow=local is GCC's spelling; clang (fuzz builds) does not know it and would warn.
function(tactile_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                                           $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                                           -Wno-unused-parameter)
endfunction()
