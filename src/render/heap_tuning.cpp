#include "render/heap_tuning.hpp"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#define ATTITUDE_GLIBC_HEAP 1
#else
#define ATTITUDE_GLIBC_HEAP 0
#endif

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ATTITUDE_OWN_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ATTITUDE_OWN_ALLOCATOR 1
#endif
#ifndef ATTITUDE_OWN_ALLOCATOR
#define ATTITUDE_OWN_ALLOCATOR 0
#endif

namespace attitude::render {

namespace {

#if ATTITUDE_GLIBC_HEAP && !ATTITUDE_OWN_ALLOCATOR
constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::uintptr_t kHugePage = 2 * kMiB;  // x86-64's and arm64's (4 KiB base pages) PMD size

HeapTuning tune() {
    HeapTuning t;
    // 32 MiB is the largest threshold glibc accepts; a 4-sample target up to
    // about 1920x1080 fits under it, larger ones stay separate mappings.
    if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * kMiB)) != 1) return t;
    // Grow the heap 128 MiB at a time (address space only until touched), and
    // keep up to 256 MiB of freed memory instead of returning it: the next
    // frame's buffers reuse pages already faulted in.
    (void)mallopt(M_TOP_PAD, static_cast<int>(128 * kMiB));
    (void)mallopt(M_TRIM_THRESHOLD, static_cast<int>(256 * kMiB));
    // Every thread allocates from that heap too: the PNG writer's and
    // llvmpipe's threads would each start an arena of their own, fresh 4 KiB
    // pages again (about 10 ms of a shot). They allocate little and seldom,
    // so sharing one arena's lock costs nothing measurable.
    (void)mallopt(M_ARENA_MAX, 1);
    t.applied = true;
    // One allocation grows the heap by the pad now, so that one madvise
    // covers where the device's buffers will be carved from.
    const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
    void* const probe = std::malloc(kMiB);
    const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
    const auto at = reinterpret_cast<std::uintptr_t>(probe);
    // The probe starts where the heap's free top began, which may lie below
    // the old break; from there to the new break is all heap.
    if (probe != nullptr && after > before && at < after && after - at >= kMiB) {
        const std::uintptr_t begin = (at + kHugePage - 1) & ~(kHugePage - 1);
        const std::uintptr_t end = after & ~(kHugePage - 1);
        // EINVAL without THP in the kernel: the heap stays as it was.
        if (end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0)
            t.advised = end - begin;
    }
    std::free(probe);
    return t;
}
#else
HeapTuning tune() {
    return {};
}
#endif

}  // namespace

HeapTuning tune_heap_for_rendering() {
    static const HeapTuning tuning = tune();
    return tuning;
}

}  // namespace attitude::render
