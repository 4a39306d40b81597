#pragma once
// Internal to the libraries (libgeom, libeval): large buffers on transparent huge pages.
//
// Why: on the virtual machines this project runs on, the first touch of fresh memory costs
// about 2 ms per MiB with 4 KiB pages (~8 us a page fault; a 1M-point distance field and its
// temporaries are ~150 MiB), and 0.05-1.5 ms per MiB with 2 MiB pages. The kernel
// gives huge pages to anonymous memory only where asked (transparent_hugepage=madvise), so
// every large vector is reserved first, advised, and only then filled.
//
// And the first touch is spread over the cores (prefault_in_parallel), where a vector's
// assign or push_back would fault it in on the calling thread alone: on these machines
// memory freed a second or more ago goes back to the host, and faulting 200 MiB of it in
// again takes ~280 ms on one thread but ~110 ms on two (doc/benchmarks.md, "first touch
// in parallel").
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tactile::geom::detail {

// Below this a buffer is not worth a system call.
constexpr std::size_t kHugePageMinBytes = std::size_t{4} << 20;

inline void advise_huge_pages(void* data, std::size_t bytes) {
  if (bytes < kHugePageMinBytes) return;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  // Advice only: where the kernel declines, the memory simply stays on small pages.
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// Writes one byte of every 4 KiB page of [data, data + bytes) (raw storage: the caller
// constructs its objects there afterwards) from the threads of the current TBB arena.
// Does nothing below kHugePageMinBytes. Defined in src/huge_pages.cpp.
void prefault_in_parallel(void* data, std::size_t bytes);

// Room for n elements in the empty vector `v` (for push_back), on huge pages when large:
// advised before anything touches the new storage, then faulted in in parallel.
template <class T, class A>
void reserve_on_huge_pages(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
  prefault_in_parallel(v.data(), v.capacity() * sizeof(T));
}

// Makes `v` hold n copies of `value`, with fresh storage on huge pages when it must grow.
template <class T, class A>
void assign_on_huge_pages(std::vector<T, A>& v, std::size_t n, const T& value) {
  if (v.capacity() < n) {
    std::vector<T, A>().swap(v);
    reserve_on_huge_pages(v, n);
  }
  v.assign(n, value);
}

// A vector of n copies of `value` on huge pages (when large enough).
template <class T>
std::vector<T> huge_vector(std::size_t n, const T& value) {
  std::vector<T> v;
  assign_on_huge_pages(v, n, value);
  return v;
}

}  // namespace tactile::geom::detail
