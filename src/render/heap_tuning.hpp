// The process heap set up for a software driver's frame buffers.
//
// Mesa's llvmpipe keeps every render target in ordinary malloc'd memory and
// clears it when it is made: a 1280x720 frame at 4 samples is 14.7 MB of
// colour and 14.7 MB of depth. glibc hands such blocks out as fresh mmap
// regions, so every 4 KiB page of them costs a page fault on first touch, and
// so do LLVM's own allocations while it loads and compiles. On the 2-core VMs
// this project is measured on a fault costs about 11 us, and one `attitude
// shot` took about 18,000 of them (roughly 200 ms of a 0.39 s run).
//
// tune_heap_for_rendering() asks glibc (mallopt(3)) to serve blocks of up to
// 32 MiB from its main heap, to every thread, to grow that heap in large
// steps and not to give freed memory back, and then marks the heap for
// transparent huge pages (madvise(2), MADV_HUGEPAGE): one fault per 2 MiB
// instead of per 4 KiB. The same shot then takes about 5,000 faults. The
// result is the same process memory, a few MB more resident at most.
//
// For short rendering runs (attitude shot, attitude golden). Call it on the
// main thread before any other thread starts and before the device is made. Elsewhere than glibc on
// Linux, and under the address, thread or memory sanitizer (which bring their own allocator), it
// does nothing.
#pragma once

#include <cstddef>

namespace attitude::render {

struct HeapTuning {
    bool applied = false;     // the mallopt settings were made
    std::size_t advised = 0;  // bytes of heap marked for huge pages (0: none, e.g. no THP)
};

// Once per process; later calls return the first call's result.
HeapTuning tune_heap_for_rendering();

}  // namespace attitude::render
