#include <humanav/runtime/allocator.hpp>

#include <malloc.h>

namespace humanav::runtime {

void keep_freed_memory_for_large_messages() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);   // blocks below 64 MiB come from the heap ...
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // ... and stay there when freed
  mallopt(M_TOP_PAD, 16 << 20);
}

}  // namespace humanav::runtime
