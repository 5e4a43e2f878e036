#include "render/image.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>
#include <stb/stb_image.h>

namespace attitude::render {

namespace {
void append(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
}
}  // namespace

Result<bool> write_png(const Image& image, const std::string& path) {
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
        return error(path + ": internal error: the image is empty or inconsistent");
    std::vector<std::uint8_t> png;
    // Level 8 (stb's default) spends most of a frame's time in zlib for a few
    // per cent smaller files; 4 keeps sequences fast. Fixed, so the bytes
    // stay the same from run to run.
    stbi_write_png_compression_level = 4;
    if (!stbi_write_png_to_func(&append, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
        return error(path + ": PNG encoding failed");
    const std::string tmp = path + ".tmp-" + std::to_string(getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return error(path + ": cannot write (" + std::strerror(errno) + ")");
    const bool written = std::fwrite(png.data(), 1, png.size(), f) == png.size();
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
        std::remove(tmp.c_str());
        return error(path + ": cannot write (disk full?)");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        return error(path + ": cannot write (" + why + ")");
    }
    return true;
}

Result<Image> read_png(const std::string& path) {
    int w = 0, h = 0, c = 0;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return error(path + ": cannot be opened (" + std::strerror(errno) + ")");
    std::vector<std::uint8_t> bytes;
    std::uint8_t buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
    unsigned char* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &c, 4);
    if (!pixels) return error(path + ": not a PNG image (" + std::string(stbi_failure_reason()) + ")");
    Image image{w, h, std::vector<std::uint8_t>(pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)};
    stbi_image_free(pixels);
    return image;
}

}  // namespace attitude::render
