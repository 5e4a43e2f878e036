// PNG output: our own writer over zlib's deflate (PNG specification, ISO/IEC
// 15948), chosen over stb_image_write and libpng by measurement on the
// project's 1280x720 frames (tools/bench/README.md, "PNG encoder"): one
// filter for every row and a low deflate level make it several times faster
// than stb's encoder, with smaller files. Input is read with stb_image.
#include "render/image.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <stb/stb_image.h>

namespace attitude::render {

namespace {

// Rendered frames are flat colour runs and smooth gradients: filter Sub
// (each byte less the one a pixel to its left) makes both runs of zeros, and
// deflate level 2 finds them at about a sixth of stb's level-4 time. Both are
// fixed, so the bytes depend only on the pixels (and the zlib build).
constexpr int kFilterSub = 1;
constexpr int kDeflateLevel = 2;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

// length, type, data, CRC-32 of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
    put_u32(out, static_cast<std::uint32_t>(size));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    if (size) out.insert(out.end(), data, data + size);
    put_u32(out, static_cast<std::uint32_t>(crc32(0, out.data() + start, static_cast<uInt>(size + 4))));
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_png(const Image& image) {
    const auto w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != w * h * 4)
        return error("internal error: the image is empty or inconsistent");
    // An opaque image is written as RGB: a quarter less to compress, and
    // every reader gives back alpha 255.
    bool opaque = true;
    for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
    const std::size_t channels = opaque ? 3 : 4, stride = w * channels;

    z_stream z{};
    if (deflateInit2(&z, kDeflateLevel, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return error("PNG encoding failed (zlib: deflateInit2)");
    std::vector<std::uint8_t> compressed(deflateBound(&z, static_cast<uLong>((stride + 1) * h)));
    z.next_out = compressed.data();
    z.avail_out = static_cast<uInt>(compressed.size());
    std::vector<std::uint8_t> row(stride + 1);
    int status = Z_OK;
    for (std::size_t y = 0; y < h && status == Z_OK; ++y) {
        const std::uint8_t* src = image.rgba.data() + y * w * 4;
        row[0] = kFilterSub;
        std::uint8_t* dst = row.data() + 1;
        std::uint8_t left[4] = {0, 0, 0, 0};
        for (std::size_t x = 0; x < w; ++x, src += 4, dst += channels)
            for (std::size_t c = 0; c < channels; ++c) {
                dst[c] = static_cast<std::uint8_t>(src[c] - left[c]);
                left[c] = src[c];
            }
        z.next_in = row.data();
        z.avail_in = static_cast<uInt>(row.size());
        status = deflate(&z, y + 1 == h ? Z_FINISH : Z_NO_FLUSH);
    }
    const bool finished = status == Z_STREAM_END;
    compressed.resize(z.total_out);
    deflateEnd(&z);
    if (!finished) return error("PNG encoding failed (zlib: deflate)");

    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    png.reserve(compressed.size() + 64);
    std::uint8_t header[13];
    for (int i = 0; i < 4; ++i) {
        header[i] = static_cast<std::uint8_t>(w >> (24 - 8 * i));
        header[4 + i] = static_cast<std::uint8_t>(h >> (24 - 8 * i));
    }
    header[8] = 8;                  // bits per channel
    header[9] = opaque ? 2 : 6;     // colour type: RGB or RGBA
    header[10] = header[11] = 0;    // deflate, adaptive filtering (one filter per row)
    header[12] = 0;                 // no interlace
    put_chunk(png, "IHDR", header, sizeof header);
    put_chunk(png, "IDAT", compressed.data(), compressed.size());
    put_chunk(png, "IEND", nullptr, 0);
    return png;
}

Result<bool> write_png(const Image& image, const std::string& path) {
    auto png = encode_png(image);
    if (!png) return error(path + ": " + png.error().message);
    const std::string tmp = path + ".tmp-" + std::to_string(getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return error(path + ": cannot write (" + std::strerror(errno) + ")");
    const bool written = std::fwrite(png->data(), 1, png->size(), f) == png->size();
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
