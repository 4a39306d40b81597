#include "allocator.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

#ifdef TACTILE_MIMALLOC
#include <mimalloc.h>
#endif

namespace tactile::cli {

const char* configure_allocator(int argc, char** argv) {
#ifdef TACTILE_MIMALLOC
  if (std::getenv("MIMALLOC_LARGE_OS_PAGES") == nullptr) {
    // mimalloc reads its options when the process starts, and by main it has already taken
    // its first 32 MiB segment on small pages, which the next large buffers fill (5,800
    // page faults more for the 1M-point C2M of doc/benchmarks.md: 0.49 s instead of
    // 0.46 s). So `tactile eval`, the command with large buffers, starts again once with the
    // option in its environment, which costs ~11 ms; the other commands, and eval where the
    // restart fails (no /proc), set the option for the memory taken from now on.
    setenv("MIMALLOC_LARGE_OS_PAGES", "1", 1);
    if (argc > 1 && std::strcmp(argv[1], "eval") == 0) execv("/proc/self/exe", argv);
    mi_option_set_enabled(mi_option_large_os_pages, true);
  }
  return "mimalloc (huge pages)";
#else
  (void)argc;
  (void)argv;
  return "glibc malloc";
#endif
}

}  // namespace tactile::cli
