// PNG output: our own writer over zlib's deflate (PNG specification, ISO/IEC
// 15948), chosen over stb_image_write and libpng by measurement on the
// project's 1280x720 frames (tools/bench/README.md, "PNG encoder"): one
// filter for every row and a low deflate level make it several times faster
// than stb's encoder, with smaller files. Input is read with stb_image.
#include "render/image.hpp"

#include <fcntl.h>
#include <stb/stb_image.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <system_error>
#include <thread>

#include "core/atomic_file.hpp"
#include "model/png_guard.hpp"

namespace attitude::render {

namespace {

// Rendered frames are flat colour runs and smooth gradients: filter Sub
// (each byte less the one a pixel to its left) makes both runs of zeros, and
// deflate level 2 finds them at about a sixth of stb's level-4 time. Both are
// fixed, so the bytes depend only on the pixels (and the zlib build).
constexpr int kFilterSub = 1;
constexpr int kDeflateLevel = 2;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8)
        out.push_back(static_cast<std::uint8_t>(v >> shift));
}

// length, type, data, CRC-32 of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data,
               std::size_t size) {
    put_u32(out, static_cast<std::uint32_t>(size));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    if (size) out.insert(out.end(), data, data + size);
    put_u32(out,
            static_cast<std::uint32_t>(crc32(0, out.data() + start, static_cast<uInt>(size + 4))));
}

// Rows [first, last) filtered and deflated as raw deflate data (RFC 1951, no
// zlib wrapper). A piece that is not the last ends with a sync flush, on a
// byte boundary and without the final-block bit, so that the next piece's
// blocks follow it in one valid stream; the next piece starts with an empty
// window, which costs a few hundred bytes over one stream.
struct DeflatedRows {
    std::vector<std::uint8_t> bytes;
    uLong adler = 1;         // Adler-32 of the filtered rows (what the reader inflates)
    std::size_t length = 0;  // their byte count
    bool ok = false;
};

DeflatedRows deflate_rows(const Image& image, std::size_t channels, std::size_t first,
                          std::size_t last, bool last_piece) {
    DeflatedRows out;
    const auto w = static_cast<std::size_t>(image.width);
    const std::size_t stride = w * channels;
    z_stream z{};
    if (deflateInit2(&z, kDeflateLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return out;
    out.length = (stride + 1) * (last - first);
    // The output grows as deflate fills it: a frame compresses to a few per
    // cent of its rows, and a buffer of deflateBound's size would be zeroed,
    // every page of it touched, for nothing.
    out.bytes.resize(std::min<std::size_t>(deflateBound(&z, static_cast<uLong>(out.length)),
                                           std::size_t{256} << 10));
    z.next_out = out.bytes.data();
    z.avail_out = static_cast<uInt>(out.bytes.size());
    // deflate returns when its input is used up or its output full; full, it
    // gets more room and goes on.
    const auto run = [&](int flush) {
        for (;;) {
            const int status = deflate(&z, flush);
            if (status != Z_OK || z.avail_out > 0) return status;
            const std::size_t used = out.bytes.size();
            out.bytes.resize(2 * used);
            z.next_out = out.bytes.data() + used;
            z.avail_out = static_cast<uInt>(out.bytes.size() - used);
        }
    };
    const int finish = last_piece ? Z_FINISH : Z_SYNC_FLUSH;
    std::vector<std::uint8_t> row(stride + 1);
    int status = Z_OK;
    for (std::size_t y = first; y < last && status == Z_OK; ++y) {
        const std::uint8_t* src = image.rgba.data() + y * w * 4;
        row[0] = kFilterSub;
        std::uint8_t* dst = row.data() + 1;
        std::uint8_t left[4] = {0, 0, 0, 0};
        for (std::size_t x = 0; x < w; ++x, src += 4, dst += channels)
            for (std::size_t c = 0; c < channels; ++c) {
                dst[c] = static_cast<std::uint8_t>(src[c] - left[c]);
                left[c] = src[c];
            }
        out.adler = adler32(out.adler, row.data(), static_cast<uInt>(row.size()));
        z.next_in = row.data();
        z.avail_in = static_cast<uInt>(row.size());
        status = run(y + 1 < last ? Z_NO_FLUSH : finish);
    }
    if (first == last) status = run(finish);
    out.ok = last_piece ? status == Z_STREAM_END : status == Z_OK && z.avail_in == 0;
    out.bytes.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

// Ancillary chunks (PNG specification, 11.3): sRGB with the gAMA and cHRM
// values section 11.3.3.5 gives for it, pHYs, tEXt and iTXt (keyword,
// compression flag and method, empty language and translated keyword, then
// the text).
void put_info_chunks(std::vector<std::uint8_t>& png, const PngInfo& info) {
    if (info.srgb) {
        const std::uint8_t intent = 0;  // perceptual
        put_chunk(png, "sRGB", &intent, 1);
        std::vector<std::uint8_t> gamma;
        put_u32(gamma, 45455);
        put_chunk(png, "gAMA", gamma.data(), gamma.size());
        std::vector<std::uint8_t> chromaticities;
        for (std::uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u})
            put_u32(chromaticities, v);
        put_chunk(png, "cHRM", chromaticities.data(), chromaticities.size());
    }
    if (info.dpi) {
        std::vector<std::uint8_t> phys;
        const auto per_metre = static_cast<std::uint32_t>(std::lround(*info.dpi / 0.0254));
        put_u32(phys, per_metre);
        put_u32(phys, per_metre);
        phys.push_back(1);  // unit: the metre
        put_chunk(png, "pHYs", phys.data(), phys.size());
    }
    const auto put_itxt = [&](const char* keyword, const std::string& text, bool compress) {
        std::vector<std::uint8_t> data(keyword, keyword + std::strlen(keyword));
        data.insert(data.end(), {0, std::uint8_t(compress ? 1 : 0), 0, 0, 0});
        if (compress) {
            uLongf size = compressBound(static_cast<uLong>(text.size()));
            std::vector<std::uint8_t> packed(size);
            if (compress2(packed.data(), &size, reinterpret_cast<const Bytef*>(text.data()),
                          static_cast<uLong>(text.size()), Z_BEST_COMPRESSION) != Z_OK)
                return false;
            data.insert(data.end(), packed.begin(),
                        packed.begin() + static_cast<std::ptrdiff_t>(size));
        } else {
            data.insert(data.end(), text.begin(), text.end());
        }
        put_chunk(png, "iTXt", data.data(), data.size());
        return true;
    };
    // Software as tEXt (Latin-1, which a version string is), which every
    // reader shows; the scenario as iTXt, UTF-8 and compressed.
    if (!info.software.empty()) {
        std::vector<std::uint8_t> data{'S', 'o', 'f', 't', 'w', 'a', 'r', 'e', 0};
        data.insert(data.end(), info.software.begin(), info.software.end());
        put_chunk(png, "tEXt", data.data(), data.size());
    }
    if (!info.scenario.empty()) put_itxt(kScenarioKeyword, info.scenario, true);
    if (!info.crop.empty()) put_itxt(kCropKeyword, info.crop, false);
}

}  // namespace

std::optional<PixelRect> content_bounds(const Image& image, const std::uint8_t background[3],
                                        bool transparent, int tolerance) {
    int left = image.width, right = -1, top = image.height, bottom = -1;
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t* p = image.pixel(0, y);
        for (int x = 0; x < image.width; ++x, p += 4) {
            const bool content = transparent
                                     ? p[3] != 0
                                     : std::abs(int(p[0]) - int(background[0])) > tolerance ||
                                           std::abs(int(p[1]) - int(background[1])) > tolerance ||
                                           std::abs(int(p[2]) - int(background[2])) > tolerance;
            if (!content) continue;
            left = std::min(left, x), right = std::max(right, x);
            top = std::min(top, y), bottom = std::max(bottom, y);
        }
    }
    if (right < 0) return std::nullopt;
    return PixelRect{left, top, right - left + 1, bottom - top + 1};
}

PixelRect with_margin(const PixelRect& rect, int margin, int width, int height) {
    const int x0 = std::max(0, rect.x - margin), y0 = std::max(0, rect.y - margin);
    const int x1 = std::min(width, rect.x + rect.width + margin),
              y1 = std::min(height, rect.y + rect.height + margin);
    return {x0, y0, x1 - x0, y1 - y0};
}

Image cropped(const Image& image, const PixelRect& rect) {
    Image out{rect.width, rect.height,
              std::vector<std::uint8_t>(static_cast<std::size_t>(rect.width) *
                                        static_cast<std::size_t>(rect.height) * 4)};
    for (int y = 0; y < rect.height; ++y)
        std::memcpy(out.pixel(0, y), image.pixel(rect.x, rect.y + y),
                    static_cast<std::size_t>(rect.width) * 4);
    return out;
}

Result<std::optional<std::string>> png_text(const std::uint8_t* bytes, std::size_t size,
                                            const std::string& keyword, const std::string& name,
                                            std::size_t max_bytes) {
    if (!model::has_png_signature(bytes, size))
        return error(name + ": not a PNG file (it does not start with the PNG signature)");
    for (auto chunk = model::png_chunk_at(bytes, size, 8); chunk;
         chunk = model::png_chunk_at(bytes, size, chunk->next_offset())) {
        if (!chunk->whole)
            return error(name + ": a PNG chunk at byte " + std::to_string(chunk->offset) +
                         " runs past the end of the file");
        if (chunk->is("IEND")) break;
        if (chunk->is("iTXt")) {
            const std::uint8_t* data = chunk->data;
            const auto* end = data + chunk->length;
            const auto* nul = std::find(data, end, std::uint8_t{0});
            if (std::string(data, nul) == keyword) {
                const auto bad = [&](const std::string& why) {
                    return error(name + ": its iTXt chunk \"" + keyword + "\" " + why);
                };
                if (end - nul < 3) return bad("is cut short");
                const bool compressed = nul[1] != 0;
                if (nul[1] > 1 || nul[2] != 0) return bad("has an unknown compression");
                const auto* language_end = std::find(nul + 3, end, std::uint8_t{0});
                if (language_end == end) return bad("is cut short");
                const auto* translated_end = std::find(language_end + 1, end, std::uint8_t{0});
                if (translated_end == end) return bad("is cut short");
                const auto* text = translated_end + 1;
                const auto text_size = static_cast<std::size_t>(end - text);
                if (!compressed) {
                    if (text_size > max_bytes)
                        return bad("holds more than " + std::to_string(max_bytes) + " bytes");
                    return std::optional<std::string>(std::string(text, end));
                }
                // Inflated in steps, so that a small chunk cannot expand
                // into gigabytes: at most max_bytes, else refused.
                z_stream z{};
                if (inflateInit(&z) != Z_OK) return bad("cannot be inflated (zlib)");
                std::string out;
                std::uint8_t buffer[16384];
                z.next_in = const_cast<Bytef*>(text);
                z.avail_in = static_cast<uInt>(text_size);
                int status = Z_OK;
                while (status == Z_OK) {
                    z.next_out = buffer;
                    z.avail_out = sizeof buffer;
                    status = inflate(&z, Z_NO_FLUSH);
                    out.append(reinterpret_cast<const char*>(buffer), sizeof buffer - z.avail_out);
                    if (out.size() > max_bytes) {
                        inflateEnd(&z);
                        return bad("holds more than " + std::to_string(max_bytes) + " bytes");
                    }
                    if (status == Z_OK && z.avail_in == 0 && z.avail_out != 0)
                        status = Z_BUF_ERROR;  // stream cut short
                }
                inflateEnd(&z);
                if (status != Z_STREAM_END) return bad("is not a whole zlib stream");
                return std::optional<std::string>(std::move(out));
            }
        }
    }
    return std::optional<std::string>();
}

Result<std::vector<std::uint8_t>> encode_png(const Image& image, int threads, const PngInfo& info) {
    const auto w = static_cast<std::size_t>(image.width),
               h = static_cast<std::size_t>(image.height);
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != w * h * 4)
        return error("internal error: the image is empty or inconsistent");
    // An opaque image is written as RGB: a quarter less to compress, and
    // every reader gives back alpha 255.
    bool opaque = true;
    for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4)
        opaque = image.rgba[i] == 255;
    const std::size_t channels = opaque ? 3 : 4;

    // The top and bottom halves are deflated as two independent pieces,
    // always, so the bytes are the same whether one thread or two made them.
    const std::size_t middle = h / 2;
    DeflatedRows top, bottom;
    std::thread helper;
    if (threads > 1 && middle > 0) {
        try {
            helper = std::thread([&] { top = deflate_rows(image, channels, 0, middle, false); });
        } catch (const std::system_error&) {  // no thread to be had: this one does both halves
        }
    }
    struct JoinOnExit {
        std::thread& thread;
        ~JoinOnExit() {
            if (thread.joinable()) thread.join();
        }
    } join_on_exit{helper};
    bottom = deflate_rows(image, channels, middle, h, true);
    if (helper.joinable())
        helper.join();
    else
        top = deflate_rows(image, channels, 0, middle, false);
    if (!top.ok || !bottom.ok) return error("PNG encoding failed (zlib: deflate)");

    // The zlib stream (RFC 1950): header, the pieces, the Adler-32 of all the
    // filtered rows.
    std::vector<std::uint8_t> compressed = {
        0x78, 0x5e};  // deflate, 32 KiB window, "fast" level; a multiple of 31
    compressed.reserve(2 + top.bytes.size() + bottom.bytes.size() + 4);
    compressed.insert(compressed.end(), top.bytes.begin(), top.bytes.end());
    compressed.insert(compressed.end(), bottom.bytes.begin(), bottom.bytes.end());
    put_u32(compressed, static_cast<std::uint32_t>(adler32_combine(
                            top.adler, bottom.adler, static_cast<z_off_t>(bottom.length))));

    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    png.reserve(compressed.size() + 64);
    std::uint8_t header[13];
    for (int i = 0; i < 4; ++i) {
        header[i] = static_cast<std::uint8_t>(w >> (24 - 8 * i));
        header[4 + i] = static_cast<std::uint8_t>(h >> (24 - 8 * i));
    }
    header[8] = 8;                // bits per channel
    header[9] = opaque ? 2 : 6;   // colour type: RGB or RGBA
    header[10] = header[11] = 0;  // deflate, adaptive filtering (one filter per row)
    header[12] = 0;               // no interlace
    put_chunk(png, "IHDR", header, sizeof header);
    put_info_chunks(png, info);
    put_chunk(png, "IDAT", compressed.data(), compressed.size());
    put_chunk(png, "IEND", nullptr, 0);
    return png;
}

Result<bool> write_png(const Image& image, const std::string& path, int threads,
                       const PngInfo& info) {
    auto png = encode_png(image, threads, info);
    if (!png) return error(path + ": " + png.error().message);
    return write_file_atomically(path, *png);
}
Result<Image> decode_png(const std::uint8_t* bytes, std::size_t size, const std::string& name,
                         const PngLimits& limits) {
    if (!model::has_png_signature(bytes, size))
        return error(name + ": not a PNG file (it does not start with the PNG signature)");
    if (const std::string problem = model::png_problem(bytes, size); !problem.empty())
        return error(name + ": " + problem);
    if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        return error(name + ": " + std::to_string(size) +
                     " bytes is more than a PNG read back may have");
    const int length = static_cast<int>(size);
    // The size from the IHDR chunk, which the PNG specification puts first,
    // checked here: stb_image's own cap (16384) would be reported as
    // "unknown image type", and below it a header alone can make it
    // allocate gigabytes.
    const auto header = model::png_chunk_at(bytes, size, 8);
    if (!header || !header->whole || header->length != 13 || !header->is("IHDR"))
        return error(
            name + ": not a PNG image that can be decoded (its first chunk is not a 13-byte IHDR)");
    const std::uint64_t uw = model::read_be32(header->data),
                        uh = model::read_be32(header->data + 4);
    if (uw == 0 || uh == 0 || uw > limits.max_side || uh > limits.max_side ||
        uw * uh > limits.max_pixels)
        return error(
            name + ": " + std::to_string(uw) + "x" + std::to_string(uh) + " is " +
            (uw == 0 || uh == 0 ? std::string("not an image size") : "larger than attitude reads") +
            " (at most " + std::to_string(limits.max_side) + " on a side and " +
            std::to_string(limits.max_pixels) + " pixels)");
    const int w = static_cast<int>(uw), h = static_cast<int>(uh);
    int dw = 0, dh = 0, dc = 0;
    unsigned char* pixels = stbi_load_from_memory(bytes, length, &dw, &dh, &dc, 4);
    if (!pixels)
        return error(name + ": not a PNG image that can be decoded (" +
                     std::string(stbi_failure_reason()) + ")");
    if (dw != w ||
        dh != h) {  // stb_image's header pass and its decode disagree: not a PNG to trust
        stbi_image_free(pixels);
        return error(name + ": its header and its image data disagree on the size");
    }
    Image image{w, h,
                std::vector<std::uint8_t>(pixels, pixels + static_cast<std::size_t>(uw * uh * 4))};
    stbi_image_free(pixels);
    return image;
}

Result<Image> read_png(const std::string& path, const PngLimits& limits) {
    // O_NONBLOCK: a FIFO at the path must not hang the read; fstat then says
    // it is not a regular file.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return error(path + ": cannot be opened (" + std::strerror(errno) + ")");
    struct FdCloser {
        int fd;
        ~FdCloser() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        return error(path + ": cannot be read (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode)) return error(path + ": is not a regular file");
    if (static_cast<std::uint64_t>(st.st_size) > limits.max_file_bytes)
        return error(path + ": " + std::to_string(st.st_size) + " bytes, over the limit of " +
                     (limits.max_file_bytes % (1u << 20) == 0
                          ? std::to_string(limits.max_file_bytes >> 20) + " MiB"
                          : std::to_string(limits.max_file_bytes) + " bytes") +
                     " for a PNG read back");
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
    std::size_t have = 0;
    while (have < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + have, bytes.size() - have);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return error(path + ": cannot be read (" + std::strerror(errno) + ")");
        if (n == 0) break;  // the file shrank while it was read: decode what is there
        have += static_cast<std::size_t>(n);
    }
    bytes.resize(have);
    return decode_png(bytes.data(), bytes.size(), path, limits);
}

}  // namespace attitude::render
