// render::tune_heap_for_rendering (render/heap_tuning.hpp): after it, a block
// the size of one 4-sample 1280x720 target comes from the main heap, in a
// region marked for transparent huge pages, and (where the kernel's THP mode
// allows it) is backed by huge pages once written, and another thread's
// blocks come from the same heap. Without the tuning, glibc
// maps such a block on its own with 4 KiB pages, and every check here fails.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "render/heap_tuning.hpp"

// As render/heap_tuning.cpp tells: GCC's and Clang's ways of saying that a
// sanitizer brings its own allocator.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define SANITIZER_ALLOCATOR 1
#endif
#endif

namespace {

// The /proc/self/smaps entry of the mapping that holds `address`.
struct Mapping {
    bool found = false;
    std::uintptr_t begin = 0, end = 0;
    std::string name, vm_flags;
    std::size_t anon_huge_kb = 0;
};

Mapping mapping_of(const void* address) {
    const auto at = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream smaps("/proc/self/smaps");
    Mapping m, current;
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::istringstream fields(line);
        std::string first;
        fields >> first;
        const auto dash = first.find('-');
        if (dash != std::string::npos && first.find(':') == std::string::npos) {
            if (inside) return current;
            current = {};
            current.begin = std::stoull(first.substr(0, dash), nullptr, 16);
            current.end = std::stoull(first.substr(dash + 1), nullptr, 16);
            std::string perms, offset, device, inode;
            fields >> perms >> offset >> device >> inode;
            std::getline(fields >> std::ws, current.name);
            current.found = true;
            inside = at >= current.begin && at < current.end;
        } else if (inside && first == "VmFlags:") {
            std::getline(fields, current.vm_flags);
        } else if (inside && first == "AnonHugePages:") {
            fields >> current.anon_huge_kb;
        }
    }
    if (inside) return current;
    return m;
}

std::string thp_mode() {
    std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string s;
    std::getline(f, s);
    return s;  // e.g. "always [madvise] never"
}

TEST(HeapTuning, FrameSizedBlocksComeFromAHugePageHeap) {
    const attitude::render::HeapTuning tuning = attitude::render::tune_heap_for_rendering();
#ifdef SANITIZER_ALLOCATOR
    EXPECT_FALSE(tuning.applied) << "a sanitizer's allocator is not glibc's: nothing to tune";
    GTEST_SKIP() << "sanitizer build: the tuning is off by design";
#else
    ASSERT_TRUE(tuning.applied);
    ASSERT_GE(tuning.advised, std::size_t{64} << 20)
        << "the heap was grown and marked by at least 64 MiB";
    // A second call is the first call's result, and tunes nothing again.
    EXPECT_EQ(attitude::render::tune_heap_for_rendering().advised, tuning.advised);

    constexpr std::size_t kTarget = std::size_t{1280} * 720 * 4 * 4;  // RGBA8 at 4 samples: 14.7 MB
    auto* block = static_cast<unsigned char*>(std::malloc(kTarget));
    ASSERT_NE(block, nullptr);
    const Mapping m = mapping_of(block + kTarget / 2);
    ASSERT_TRUE(m.found);
    EXPECT_EQ(m.name, "[heap]")
        << "a 14.7 MB block should come from the main heap, not a mapping of its own";
    EXPECT_NE((" " + m.vm_flags + " ").find(" hg "), std::string::npos)
        << "the heap should be marked MADV_HUGEPAGE (VmFlags 'hg'); flags: " << m.vm_flags;
    std::memset(block, 1, kTarget);
    if (thp_mode().find("[never]") == std::string::npos) {
        const Mapping written = mapping_of(block + kTarget / 2);
        EXPECT_GE(written.anon_huge_kb, std::size_t{2048})
            << "written, the block should be backed by huge pages (THP mode: " << thp_mode() << ")";
    }
    std::free(block);

    // Another thread's blocks come from the same heap (one arena for all).
    void* from_thread = nullptr;
    std::thread([&] { from_thread = std::malloc(std::size_t{1} << 20); }).join();
    ASSERT_NE(from_thread, nullptr);
    EXPECT_EQ(mapping_of(from_thread).name, "[heap]")
        << "a thread's block should come from the main heap too";
    std::free(from_thread);
#endif
}

}  // namespace
