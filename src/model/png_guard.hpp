// PNG chunk walking and what stb_image must not be given: checked before
// every decode, by the glTF loader (embedded images) and by the golden
// comparison (PNG files read back); the chunk walker also serves the text
// chunks attitude reads back (render::png_text, render::decode_png).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

namespace attitude::model {

// True when the bytes start with the 8-byte PNG signature.
bool has_png_signature(const unsigned char* bytes, std::size_t size);

// A four-byte big-endian number (PNG specification, 7.1).
std::uint32_t read_be32(const unsigned char* bytes);

// One chunk's header (PNG specification, 5.3): its length, type and data.
// `whole` says whether the data and the CRC after it lie inside the bytes;
// `data` may be read for `length` bytes only when it does.
struct PngChunk {
    std::size_t offset = 0;  // of the length field, from the file's start
    std::uint32_t length = 0;
    const unsigned char* type = nullptr;  // four bytes
    const unsigned char* data = nullptr;
    bool whole = false;

    bool is(const char (&name)[5]) const { return std::memcmp(type, name, 4) == 0; }
    // Where the next chunk starts; meaningful only when `whole`.
    std::size_t next_offset() const { return offset + 12 + std::size_t{length}; }
};

// The chunk whose length field starts at `offset`, or nothing when fewer than
// the 8 bytes of a chunk header remain there. The length is checked against
// the bytes without overflow, whatever it claims.
std::optional<PngChunk> png_chunk_at(const unsigned char* bytes, std::size_t size,
                                     std::size_t offset);

// A PNG whose first IDAT chunk is empty: stb_image grows its buffer for the
// compressed data only when a chunk needs room, so an empty first IDAT is
// copied into a buffer that does not exist yet (memcpy from stbi__getn with a
// null destination: undefined behaviour that UBSan reports; a fuzzer found
// it, tests/fuzz/found/); and an IDAT chunk that claims more bytes than
// follow it: stb_image allocates what it claims before reading (up to 2 GiB
// from a file of a few hundred bytes; found by fuzz_png). Another chunk cut
// short is left to stb_image, which refuses it cleanly. Returns the problem
// in words, "" when there is none (and for bytes that are not a PNG at all:
// other formats are not walked).
std::string png_problem(const unsigned char* bytes, std::size_t size);

}  // namespace attitude::model
