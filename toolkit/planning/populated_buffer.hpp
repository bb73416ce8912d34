#pragma once
// A std::vector allocator that maps large blocks with their pages already
// faulted in (mmap MAP_POPULATE), for the multigrid solver's work arrays.
//
// Why: on this kind of machine (a Firecracker VM) a 4 kB page first touched
// by a store costs 2.4-4.8 us of page fault, so a cold 512x512 solve spent
// ~150 ms of its ~400 faulting in its buffers. Populating a whole block in
// one mmap call skips the per-page trap and costs 1.5 ms a MB instead of
// 2.4-4.8 (measured with 1.65 MB blocks, the size of a vector over a
// 512x512 map's unknowns, 60 MB, fresh processes, load 4). Transparent huge
// pages do not help here: fresh memory is backed by the host 4 kB at a time
// anyway, and rounding blocks up to 2 MB touched more of it (a cold solve
// measured no faster). No library we use offers such an allocator, so it is
// hand-written.
//
// Only for vectors sized once (assign / resize to their final size): a block
// is populated whole, so a generous reserve() would touch memory that is
// never used. Blocks below kPopulatedMinBytes go to ::operator new.
#include <cstddef>
#include <new>
#include <vector>

namespace tagalong::planning {

constexpr std::size_t kPopulatedMinBytes = std::size_t(64) << 10;

// A block of at least kPopulatedMinBytes, page-aligned, its pages present;
// std::bad_alloc when the mapping fails.
void* populated_allocate(std::size_t bytes);
void populated_free(void* p, std::size_t bytes) noexcept;
// How many blocks populated_allocate has mapped so far (they do not go
// through operator new, so a test counting heap allocations adds this).
long populated_allocations() noexcept;

template <class T>
struct PopulatedAllocator {
  using value_type = T;
  PopulatedAllocator() = default;
  template <class U>
  PopulatedAllocator(const PopulatedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kPopulatedMinBytes) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(populated_allocate(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kPopulatedMinBytes) ::operator delete(p);
    else populated_free(p, bytes);
  }
  template <class U>
  bool operator==(const PopulatedAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const PopulatedAllocator<U>&) const noexcept { return false; }
};

template <class T>
using PopulatedVector = std::vector<T, PopulatedAllocator<T>>;

}  // namespace tagalong::planning
