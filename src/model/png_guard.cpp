#include "model/png_guard.hpp"

namespace attitude::model {

namespace {
constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
}

bool has_png_signature(const unsigned char* bytes, std::size_t size) {
    return size >= 8 && std::memcmp(bytes, kSignature, 8) == 0;
}

std::uint32_t read_be32(const unsigned char* bytes) {
    return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) |
           (std::uint32_t{bytes[2]} << 8) | std::uint32_t{bytes[3]};
}

std::optional<PngChunk> png_chunk_at(const unsigned char* bytes, std::size_t size,
                                     std::size_t offset) {
    if (offset > size || size - offset < 8) return std::nullopt;
    PngChunk chunk;
    chunk.offset = offset;
    chunk.length = read_be32(bytes + offset);
    chunk.type = bytes + offset + 4;
    chunk.data = bytes + offset + 8;
    const std::size_t after_header = size - offset - 8;  // no overflow: offset + 8 <= size
    chunk.whole = chunk.length <= after_header && after_header - chunk.length >= 4;
    return chunk;
}

std::string png_problem(const unsigned char* bytes, std::size_t size) {
    if (!has_png_signature(bytes, size)) return "";
    bool image_data = false;
    for (auto chunk = png_chunk_at(bytes, size, 8); chunk;
         chunk = png_chunk_at(bytes, size, chunk->next_offset())) {
        if (chunk->is("IDAT")) {
            if (chunk->length == 0 && !image_data) return "a PNG whose first IDAT chunk is empty";
            const std::size_t after = size - chunk->offset - 8;
            if (chunk->length > after)
                return "a PNG whose IDAT chunk at byte " + std::to_string(chunk->offset) +
                       " claims " + std::to_string(chunk->length) + " bytes, more than the " +
                       std::to_string(after) + " after it";
            image_data = true;
        }
        if (chunk->is("IEND") || !chunk->whole) break;  // cut short: stb_image refuses it
    }
    return "";
}

}  // namespace attitude::model
