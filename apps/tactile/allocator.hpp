#pragma once
// The memory allocator of the `tactile` executable.

namespace tactile::cli {

// Call first thing in main, with main's arguments. With mimalloc in the build
// (TACTILE_WITH_MIMALLOC, the default where Debian's libmimalloc-dev is installed) it puts
// mimalloc's memory on transparent huge pages, unless the environment sets
// MIMALLOC_LARGE_OS_PAGES itself (then it is left as the user set it). For `tactile eval`
// that means starting the program again once with it in the environment (allocator.cpp
// says why).
// Why: on the virtual machines measured in doc/benchmarks.md the first touch of a 4 KiB
// page costs ~8 us (2 ms a MiB); the 1M-point C2M touched 17,000 of them (~0.14 s of a
// 0.53 s run). Returns the allocator's name, for --version.
const char* configure_allocator(int argc, char** argv);

}  // namespace tactile::cli
