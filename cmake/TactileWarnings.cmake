# Warnings for our own targets only (third-party headers are included as SYSTEM).
function(tactile_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                                           -Wno-unused-parameter)
endfunction()
