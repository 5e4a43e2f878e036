// The PNG reader (render/image.cpp decode_png, read_png): what the golden
// comparison reads back from files that may come from anywhere. Each refusal
// names the file and says what is wrong; none reaches stb_image with bytes it
// must not be given (model/png_guard.hpp), and no header makes it allocate
// more than the limits.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "render/image.hpp"

namespace attitude::render {
namespace {

namespace fs = std::filesystem;

using Bytes = std::vector<std::uint8_t>;

void put_u32(Bytes& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8)
        out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void put_chunk(Bytes& out, const char* type, const Bytes& data) {
    put_u32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put_u32(out, static_cast<std::uint32_t>(
                     crc32(0, out.data() + start, static_cast<uInt>(out.size() - start))));
}

Bytes signature() {
    return {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
}

Bytes ihdr(std::uint32_t w, std::uint32_t h, std::uint8_t colour_type = 2) {
    Bytes d;
    put_u32(d, w);
    put_u32(d, h);
    d.insert(d.end(), {8, colour_type, 0, 0, 0});
    return d;
}

Bytes zlib_of(const Bytes& raw) {
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    Bytes out(size);
    EXPECT_EQ(compress(out.data(), &size, raw.data(), static_cast<uLong>(raw.size())), Z_OK);
    out.resize(size);
    return out;
}

// A w x h RGB PNG, every row filter 0, every pixel (r, g, b).
Bytes rgb_png(std::uint32_t w, std::uint32_t h, std::uint8_t r, std::uint8_t g, std::uint8_t b,
              bool empty_idat_first = false) {
    Bytes raw;
    for (std::uint32_t y = 0; y < h; ++y) {
        raw.push_back(0);
        for (std::uint32_t x = 0; x < w; ++x)
            raw.insert(raw.end(), {r, g, b});
    }
    Bytes png = signature();
    put_chunk(png, "IHDR", ihdr(w, h));
    if (empty_idat_first) put_chunk(png, "IDAT", {});
    put_chunk(png, "IDAT", zlib_of(raw));
    put_chunk(png, "IEND", {});
    return png;
}

Result<Image> decode(const Bytes& bytes, const PngLimits& limits = {}) {
    return decode_png(bytes.data(), bytes.size(), "golden/x.png", limits);
}

TEST(PngReader, DecodesAPngItDidNotWrite) {
    auto image = decode(rgb_png(3, 2, 10, 20, 30));
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 3);
    EXPECT_EQ(image->height, 2);
    for (int i = 0; i < 6; ++i)
        EXPECT_EQ(Bytes(image->rgba.begin() + 4 * i, image->rgba.begin() + 4 * i + 4),
                  (Bytes{10, 20, 30, 255}));
}

TEST(PngReader, RefusesWhatIsNotAPngWithTheFileNamed) {
    // A JPEG's first bytes: stb_image would decode a JPEG, but a golden is a PNG.
    auto jpeg = decode({0xff, 0xd8, 0xff, 0xe0, 0, 16, 'J', 'F', 'I', 'F', 0});
    ASSERT_FALSE(jpeg.ok());
    EXPECT_EQ(jpeg.error().message,
              "golden/x.png: not a PNG file (it does not start with the PNG signature)");
    auto empty = decode({});
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().message,
              "golden/x.png: not a PNG file (it does not start with the PNG signature)");
}

// The bytes that made stb_image copy into a buffer it had not allocated (the
// loader's fuzzer found them in an embedded image, issue 16): refused here
// too, before stb_image sees them.
TEST(PngReader, RefusesAnEmptyFirstIdatBeforeStbImageSeesIt) {
    auto image = decode(rgb_png(2, 2, 1, 2, 3, /*empty_idat_first=*/true));
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.error().message, "golden/x.png: a PNG whose first IDAT chunk is empty");
}

// fuzz_png's out-of-memory input (tests/fuzz/found/png/): an IDAT claiming
// 1.4 GB in a file of 341 bytes, for which stb_image would allocate 2 GiB
// before reading; and one made here claiming 2 GiB.
TEST(PngReader, RefusesAnIdatThatClaimsMoreThanTheFileHas) {
    Bytes png = signature();
    put_chunk(png, "IHDR", ihdr(2, 2));
    const std::size_t at = png.size();
    put_u32(png, 0x80000000u);
    png.insert(png.end(), {'I', 'D', 'A', 'T', 1, 2, 3, 4});
    auto image = decode(png);
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.error().message, "golden/x.png: a PNG whose IDAT chunk at byte " +
                                         std::to_string(at) +
                                         " claims 2147483648 bytes, more than the 4 after it");
    const std::string found =
        std::string(ATTITUDE_SOURCE_DIR) + "/tests/fuzz/found/png/idat-claims-2-gib.png";
    auto from_fuzzer = read_png(found);
    ASSERT_FALSE(from_fuzzer.ok());
    EXPECT_EQ(from_fuzzer.error().message, found +
                                               ": a PNG whose IDAT chunk at byte 130 claims "
                                               "1493172224 bytes, more than the 203 after it");
}

TEST(PngReader, RefusesAHeaderThatAsksForMoreThanTheLimits) {
    // 20000 x 20000 in the header and a few bytes of data: without the limit
    // stb_image would allocate 1.6 GB before finding the data short.
    Bytes png = signature();
    put_chunk(png, "IHDR", ihdr(20000, 20000));
    put_chunk(png, "IDAT", zlib_of(Bytes(100, 0)));
    put_chunk(png, "IEND", {});
    auto big = decode(png);
    ASSERT_FALSE(big.ok());
    EXPECT_EQ(big.error().message,
              "golden/x.png: 20000x20000 is larger than attitude reads (at most 16384 on a side "
              "and 67108864 pixels)");
    auto small_limits = decode(rgb_png(64, 64, 0, 0, 0), PngLimits{1 << 20, 32, 1024});
    ASSERT_FALSE(small_limits.ok());
    EXPECT_EQ(
        small_limits.error().message,
        "golden/x.png: 64x64 is larger than attitude reads (at most 32 on a side and 1024 pixels)");
}

TEST(PngReader, RefusesTruncatedAndCorruptData) {
    Bytes png = rgb_png(16, 16, 5, 6, 7);
    for (std::size_t cut : {std::size_t{8}, std::size_t{20}, std::size_t{40}, png.size() - 20}) {
        auto image = decode(Bytes(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(cut)));
        ASSERT_FALSE(image.ok()) << "cut at " << cut;
        // Cut before the image data: stb_image's refusal; inside it: the
        // guard's, before stb_image would allocate what the chunk claims.
        const std::string& m = image.error().message;
        EXPECT_TRUE(m.rfind("golden/x.png: not a PNG image that can be decoded (", 0) == 0 ||
                    m.rfind("golden/x.png: a PNG whose IDAT chunk at byte 33 claims ", 0) == 0)
            << m;
    }
}

// The chunks beside the pixels (PngInfo) and the text read back (png_text).
TEST(PngText, WhatIsWrittenIsReadBack) {
    Image image{4, 3, std::vector<std::uint8_t>(48, 200)};
    PngInfo info;
    info.srgb = true;
    info.dpi = 300;
    info.software = "attitude test";
    info.scenario = std::string("{\"description\": \"Kardanische Sperre \xe2\x80\x94\"}") +
                    std::string(5000, ' ');
    auto png = encode_png(image, 1, info);
    ASSERT_TRUE(png.ok());
    auto text = png_text(png->data(), png->size(), kScenarioKeyword, "fig.png", 1 << 20);
    ASSERT_TRUE(text.ok()) << text.error().message;
    ASSERT_TRUE(text->has_value());
    EXPECT_EQ(**text, info.scenario);
    EXPECT_LT(png->size(), 1000u) << "the scenario is compressed";
    auto none = png_text(png->data(), png->size(), "Title", "fig.png", 1 << 20);
    ASSERT_TRUE(none.ok());
    EXPECT_FALSE(none->has_value());
    // The pixels are the same with or without the chunks.
    auto back = decode(*png);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->rgba, image.rgba);
    auto plain = encode_png(image);
    ASSERT_TRUE(plain.ok());
    EXPECT_LT(plain->size(), png->size());
    auto nothing = png_text(plain->data(), plain->size(), kScenarioKeyword, "plain.png", 1 << 20);
    ASSERT_TRUE(nothing.ok());
    EXPECT_FALSE(nothing->has_value());
}

Bytes itxt_png(const Bytes& chunk_data) {
    Bytes png = signature();
    put_chunk(png, "IHDR", ihdr(1, 1));
    put_chunk(png, "iTXt", chunk_data);
    put_chunk(png, "IEND", {});
    return png;
}

Bytes itxt_data(std::uint8_t compressed, std::uint8_t method, const Bytes& text) {
    const std::string keyword = kScenarioKeyword;
    Bytes d(keyword.begin(), keyword.end());
    d.insert(d.end(), {0, compressed, method, 0, 0});
    d.insert(d.end(), text.begin(), text.end());
    return d;
}

TEST(PngText, RefusesMalformedTextAndBombs) {
    const auto message = [](const Bytes& png, std::size_t max_bytes = 1 << 20) {
        auto r = png_text(png.data(), png.size(), kScenarioKeyword, "fig.png", max_bytes);
        return r.ok() ? std::string("ok") : r.error().message;
    };
    EXPECT_EQ(message(itxt_png(itxt_data(2, 0, {'x'}))),
              "fig.png: its iTXt chunk \"attitude-scenario\" has an unknown compression");
    EXPECT_EQ(message(itxt_png(itxt_data(1, 0, {'n', 'o', 't', ' ', 'z'}))),
              "fig.png: its iTXt chunk \"attitude-scenario\" is not a whole zlib stream");
    Bytes cut = zlib_of(Bytes(100, 'a'));
    cut.resize(cut.size() / 2);
    EXPECT_EQ(message(itxt_png(itxt_data(1, 0, cut))),
              "fig.png: its iTXt chunk \"attitude-scenario\" is not a whole zlib stream");
    // 64 MiB of zeros in a few kilobytes: refused at the limit, never inflated whole.
    EXPECT_EQ(message(itxt_png(itxt_data(1, 0, zlib_of(Bytes(64u << 20, 0)))), 1 << 20),
              "fig.png: its iTXt chunk \"attitude-scenario\" holds more than 1048576 bytes");
    const std::string keyword = kScenarioKeyword;
    Bytes no_language(keyword.begin(), keyword.end());
    no_language.insert(no_language.end(), {0, 0, 0});
    EXPECT_EQ(message(itxt_png(no_language)),
              "fig.png: its iTXt chunk \"attitude-scenario\" is cut short");
    Bytes truncated = itxt_png(itxt_data(0, 0, {'{', '}'}));
    truncated.resize(truncated.size() - 20);
    EXPECT_EQ(message(truncated), "fig.png: a PNG chunk at byte 33 runs past the end of the file");
    EXPECT_EQ(message({'G', 'I', 'F', '8', '9', 'a', 0, 0, 0}),
              "fig.png: not a PNG file (it does not start with the PNG signature)");
    EXPECT_EQ(message(itxt_png(itxt_data(0, 0, {'{', '}'}))), "ok");
}

struct PngFile : ::testing::Test {
    fs::path dir = fs::temp_directory_path() / ("attitude-png-read-" + std::to_string(::getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
};

TEST_F(PngFile, ReadsARegularFile) {
    const Bytes png = rgb_png(4, 4, 9, 8, 7);
    std::ofstream((dir / "a.png").string(), std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    auto image = read_png((dir / "a.png").string());
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 4);
}

TEST_F(PngFile, RefusesWhatIsNotARegularFileWithoutWaiting) {
    const std::string fifo = (dir / "fifo.png").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);  // no writer: a blocking open would wait for ever
    auto from_fifo = read_png(fifo);
    ASSERT_FALSE(from_fifo.ok());
    EXPECT_EQ(from_fifo.error().message, fifo + ": is not a regular file");
    auto from_folder = read_png(dir.string());
    ASSERT_FALSE(from_folder.ok());
    EXPECT_EQ(from_folder.error().message, dir.string() + ": is not a regular file");
    auto missing = read_png((dir / "none.png").string());
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().message,
              (dir / "none.png").string() + ": cannot be opened (No such file or directory)");
}

TEST_F(PngFile, RefusesAFileOverTheSizeLimit) {
    const Bytes png = rgb_png(32, 32, 1, 1, 1);
    std::ofstream((dir / "b.png").string(), std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    PngLimits limits;
    limits.max_file_bytes = 64;
    auto image = read_png((dir / "b.png").string(), limits);
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.error().message, (dir / "b.png").string() + ": " + std::to_string(png.size()) +
                                         " bytes, over the limit of 64 bytes for a PNG read back");
}

}  // namespace
}  // namespace attitude::render
