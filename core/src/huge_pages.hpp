#pragma once
// Large arrays the searches read in random order (positions, neighbour rows, distances) on
// transparent huge pages where the kernel offers them on request (Linux, THP "madvise"): a
// Dijkstra over 1e6 handholds touches a few pages per neighbour run, and with 4 KiB pages most
// of those are TLB misses (measured: 0.50 -> 0.42 s for the same search). Elsewhere, or for
// small arrays, plain allocation. The reach graph's neighbour rows are not advised: the build
// writes them once, and the kernel compacting memory for 120 MB of huge pages at 1e6 handholds
// cost more than it saved (a build of 0.5 s took 2.7 s once, and 0.9 s after).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace brachiate::detail {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;  // arrays from 4 MiB

// Asks for huge pages over the whole 2 MiB pages inside [p, p + bytes); a hint, never an error.
inline void advise_huge_pages([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < kHugeThreshold) return;
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (a + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (a + bytes) & ~(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugeThreshold) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, rounded);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugeThreshold) ::operator delete(p);
    else std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace brachiate::detail
