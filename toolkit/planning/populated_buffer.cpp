// Anonymous private mappings with MAP_POPULATE: the kernel allocates and
// zeroes every page of the block inside the one mmap call.
#include "planning/populated_buffer.hpp"

#include <sys/mman.h>

#include <atomic>

namespace tagalong::planning {

namespace {
std::atomic<long> g_mapped{0};
}  // namespace

void* populated_allocate(std::size_t bytes) {
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  g_mapped.fetch_add(1, std::memory_order_relaxed);
  return p;
}

void populated_free(void* p, std::size_t bytes) noexcept {
  if (p) munmap(p, bytes);
}

long populated_allocations() noexcept { return g_mapped.load(std::memory_order_relaxed); }

}  // namespace tagalong::planning
