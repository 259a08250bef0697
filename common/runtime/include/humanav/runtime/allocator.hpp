#pragma once
// Memory allocator settings for processes that move camera-sized messages.

namespace humanav::runtime {

/// Keeps freed memory in the process instead of returning it to the kernel: every image or
/// cloud sample allocates and frees a megabyte (the writer's serialised copy, the reader's
/// buffers), and by default glibc serves such blocks with mmap/munmap, so each one is
/// page-faulted and zeroed again — measured in ./humanav bench dds as the difference between
/// 0.44 and ~0.9 of ddsperf's image throughput. Called by run_component and the tools.
void keep_freed_memory_for_large_messages();

}  // namespace humanav::runtime
