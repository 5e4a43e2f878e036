#include "model/png_guard.hpp"

#include <cstdint>
#include <cstring>

namespace attitude::model {

namespace {
constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
}

bool has_png_signature(const unsigned char* bytes, std::size_t size) {
    return size >= 8 && std::memcmp(bytes, kSignature, 8) == 0;
}

std::string png_problem(const unsigned char* bytes, std::size_t size) {
    if (!has_png_signature(bytes, size)) return "";
    std::size_t at = 8;
    bool image_data = false;
    while (at + 8 <= size) {
        const std::uint32_t length = (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) |
                                     (std::uint32_t{bytes[at + 2]} << 8) | std::uint32_t{bytes[at + 3]};
        const unsigned char* type = bytes + at + 4;
        if (std::memcmp(type, "IDAT", 4) == 0) {
            if (length == 0 && !image_data) return "a PNG whose first IDAT chunk is empty";
            // stb_image grows its buffer to the length an IDAT claims before
            // it reads a byte: a few hundred bytes that claim 2 GiB make it
            // allocate 2 GiB (fuzz_png found it).
            if (length > size - at - 8)
                return "a PNG whose IDAT chunk at byte " + std::to_string(at) + " claims " + std::to_string(length) +
                       " bytes, more than the " + std::to_string(size - at - 8) + " after it";
            image_data = true;
        }
        if (std::memcmp(type, "IEND", 4) == 0) break;
        if (length > size - at - 8 || size - at - 8 - length < 4) break;  // truncated: stb_image refuses it
        at += 12 + std::size_t{length};
    }
    return "";
}

}  // namespace attitude::model
