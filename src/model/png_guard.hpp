// What stb_image must not be given: checked before every decode, by the glTF
// loader (embedded images) and by the golden comparison (PNG files read back).
#pragma once

#include <cstddef>
#include <string>

namespace attitude::model {

// True when the bytes start with the 8-byte PNG signature.
bool has_png_signature(const unsigned char* bytes, std::size_t size);

// A PNG whose first IDAT chunk is empty: stb_image grows its buffer for the
// compressed data only when a chunk needs room, so an empty first IDAT is
// copied into a buffer that does not exist yet (memcpy from stbi__getn with a
// null destination: undefined behaviour that UBSan reports; a fuzzer found
// it, tests/fuzz/found/); and an IDAT chunk that claims more bytes than
// follow it: stb_image allocates what it claims before reading (up to 2 GiB
// from a file of a few hundred bytes; found by fuzz_png). The chunks are
// walked with every length checked against the bytes there; another chunk
// cut short is left to stb_image, which refuses it cleanly. Returns the
// problem in words, "" when there is none (and for bytes that are not a PNG
// at all: other formats are not walked).
std::string png_problem(const unsigned char* bytes, std::size_t size);

}  // namespace attitude::model
