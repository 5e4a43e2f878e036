// How much memory the glTF loader allocates for small files (its header says
// caps "keep a hostile file from allocating ... without bound"). This binary
// replaces the global operator new/delete to count the bytes live on the heap
// through them, so it is separate from attitude_model_tests: there, the
// sanitizer build keeps AddressSanitizer's own new/delete checks.
//
// stb_image allocates with malloc and is not counted; its sizes are capped by
// the image limits. Everything else (nlohmann::json, tinygltf, the loader's
// vectors) goes through operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "model/gltf_loader.hpp"

namespace {

std::atomic<std::size_t> g_live{0}, g_peak{0};
constexpr std::size_t kHeader = alignof(std::max_align_t);

void* counted_new(std::size_t n) {
    void* block = std::malloc(n + kHeader);
    if (!block) throw std::bad_alloc();
    std::memcpy(block, &n, sizeof n);
    const std::size_t live = g_live.fetch_add(n) + n;
    std::size_t peak = g_peak.load();
    while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
    }
    return static_cast<char*>(block) + kHeader;
}

void counted_delete(void* p) noexcept {
    if (!p) return;
    char* block = static_cast<char*>(p) - kHeader;
    std::size_t n = 0;
    std::memcpy(&n, block, sizeof n);
    g_live.fetch_sub(n);
    std::free(block);
}

}  // namespace

void* operator new(std::size_t n) {
    return counted_new(n);
}
void* operator new[](std::size_t n) {
    return counted_new(n);
}
void operator delete(void* p) noexcept {
    counted_delete(p);
}
void operator delete[](void* p) noexcept {
    counted_delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
    counted_delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    counted_delete(p);
}

namespace {

using namespace attitude::model;

const std::string kFixtures = ATTITUDE_MODEL_FIXTURES;
constexpr std::size_t kMiB = 1024 * 1024;

// Peak bytes allocated above what was live before, while loading `path`.
std::size_t peak_while_loading(const std::string& path, std::string* message) {
    const std::size_t before = g_live.load();
    g_peak.store(before);
    {
        auto r = load_gltf(path);
        *message = r ? "(loaded)" : r.error().message;
    }
    return g_peak.load() - before;
}

TEST(LoaderMemory, SmallModelNeedsLittle) {
    std::string message;
    const std::size_t peak = peak_while_loading(kFixtures + "/textured.gltf", &message);
    EXPECT_EQ(message, "(loaded)");
    EXPECT_LT(peak, 1 * kMiB) << peak << " bytes";
}

TEST(LoaderMemory, CounterSeesLargeAllocations) {
    const std::size_t before = g_live.load();
    g_peak.store(before);
    // A call, not a new-expression, so that the compiler cannot elide it.
    void* big = ::operator new(8 * kMiB);
    ::operator delete(big);
    EXPECT_GE(g_peak.load() - before, 8 * kMiB);
}

// Defect: a 1.2 KB file whose COLOR_0 accessor claims 16,000,000 VEC4 floats
// (within the vertices limit) backed by a 48-byte bufferView. The message is
// right, but Extractor::floats() allocates and zero-fills the output vector
// (`std::vector<float> out(count * comps)`, 256 MB) before view_span() finds
// that the accessor runs past its bufferView. The range check should come
// first.
TEST(LoaderMemory, AccessorRangeCheckedBeforeAllocating) {
    const std::string path = kFixtures + "/defects/color_count_huge.gltf";
    std::string message;
    const std::size_t peak = peak_while_loading(path, &message);
    EXPECT_EQ(message, path +
                           ": meshes[0].primitives[0].attributes.COLOR_0 (accessors[2]): reads "
                           "255999952 bytes past the "
                           "end of bufferViews[2]");
    EXPECT_LT(peak, 16 * kMiB) << peak / kMiB << " MiB for a 1.2 KB file";
}

// Defect: precheck_json() pushes every JSON value on its stack with its full
// path as a std::string ("extras.aaaa...aaaa.bbbb...[17]") before looking at
// it, so memory is (number of values) x (path length). This 48 KB file (keys
// of 1000 characters, 40 deep, around an array of 4000 zeros) needs about
// 4000 x 40 KB = 160 MB; a 280 KB file of the same shape needs 4.8 GB
// (measured: std::bad_alloc under `ulimit -v 3000000`, "attitude: error:
// internal error: std::bad_alloc", exit 1), and the file_bytes limit allows
// 256 MB files. The path should be built only for the message.
TEST(LoaderMemory, JsonPrecheckMemoryIsLinearInTheFile) {
    std::string message;
    const std::size_t peak =
        peak_while_loading(kFixtures + "/defects/json_long_paths.gltf", &message);
    EXPECT_EQ(message, "(loaded)");
    EXPECT_LT(peak, 16 * kMiB) << peak / kMiB << " MiB for a 48 KB file";
}

// Defect: every image is decoded, used or not, and nothing caps the decoded
// bytes of all images together (image_pixels is per image, total_bytes counts
// files). This 22 KB file holds four 1024 x 1024 PNGs that no material uses:
// 16 MiB of RGBA, kept in tinygltf's model until the load ends. Measured with
// attitude info: eight unused 4096 x 4096 PNGs, a 680 KB file, take 27 s and
// 597 MB; the file_bytes limit allows 256 MB files, about 3000 such images.
// load_image() (gltf_loader.cpp) decodes whatever tinygltf hands it; it could
// decode only the images a material uses, and cap the total.
TEST(LoaderMemory, UnusedImagesAreNotDecoded) {
    std::string message;
    const std::size_t peak =
        peak_while_loading(kFixtures + "/defects/unused_images.gltf", &message);
    EXPECT_EQ(message, "(loaded)");
    EXPECT_LT(peak, 8 * kMiB) << peak / kMiB << " MiB for a 22 KB file";
}

}  // namespace
