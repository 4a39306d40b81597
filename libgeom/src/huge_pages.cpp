#include "tactile/geom/huge_pages.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace tactile::geom::detail {

void prefault_in_parallel(void* data, std::size_t bytes) {
  if (bytes < kHugePageMinBytes) return;
  constexpr std::size_t kPage = std::size_t{4} << 10;
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  // Volatile: the stores must happen although the caller overwrites the bytes later.
  volatile char* const begin = static_cast<char*>(data);
  // One huge page per task at least: a fault takes the whole 2 MiB page at once.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bytes, kHugePage),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t offset = range.begin(); offset < range.end();
                           offset += kPage)
                        begin[offset] = 0;
                    });
}

}  // namespace tactile::geom::detail
