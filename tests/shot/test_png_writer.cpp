// The PNG writer (render/image.cpp) on images with every byte value: what
// stb_image reads back is what was written, opaque (written as RGB) and not
// (RGBA), at sizes whose rows are not a multiple of anything; the bytes depend
// only on the pixels; failures leave no file.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>

#include "render/image.hpp"

namespace attitude::render {
namespace {

namespace fs = std::filesystem;

Image random_image(int w, int h, bool opaque, unsigned seed) {
    std::mt19937 rng(seed);
    Image image{
        w, h,
        std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)};
    for (std::size_t i = 0; i < image.rgba.size(); ++i)
        image.rgba[i] = opaque && i % 4 == 3 ? 255 : static_cast<std::uint8_t>(rng() >> 24);
    // Flat runs as well as noise, as in a rendered frame.
    for (int y = 0; y < h / 2; ++y)
        for (int x = 0; x < w / 3; ++x) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = 0x20, p[1] = 0x24, p[2] = 0x2a;
        }
    return image;
}

struct PngWriter : ::testing::Test {
    fs::path dir = fs::temp_directory_path() / ("attitude-png-" + std::to_string(::getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
};

TEST_F(PngWriter, WhatIsReadBackIsWhatWasWritten) {
    unsigned seed = 1;
    for (bool opaque : {true, false})
        for (auto [w, h] : {std::pair{1, 1}, {3, 7}, {1280, 720}, {257, 3}}) {
            const Image image = random_image(w, h, opaque, seed++);
            const std::string path = (dir / "x.png").string();
            ASSERT_TRUE(write_png(image, path).ok());
            auto back = read_png(path);
            ASSERT_TRUE(back.ok()) << back.error().message;
            EXPECT_EQ(back->width, w);
            EXPECT_EQ(back->height, h);
            EXPECT_TRUE(back->rgba == image.rgba)
                << w << "x" << h << (opaque ? " opaque" : " with alpha");
            auto png = encode_png(image);
            ASSERT_TRUE(png.ok());
            EXPECT_EQ((*png)[25], opaque ? 2 : 6) << "colour type: RGB when opaque, else RGBA";
        }
}

TEST_F(PngWriter, TheBytesDependOnlyOnThePixels) {
    const Image image = random_image(640, 360, false, 9);
    auto a = encode_png(image), b = encode_png(Image(image));
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(*a == *b);
}

// The IDAT data inflated by zlib itself, which checks the stream and its
// Adler-32 (stb_image does not check the latter).
std::vector<std::uint8_t> inflate_idat(const std::vector<std::uint8_t>& png) {
    std::vector<std::uint8_t> idat;
    for (std::size_t at = 8; at + 12 <= png.size();) {
        const std::size_t length = (std::size_t{png[at]} << 24) | (std::size_t{png[at + 1]} << 16) |
                                   (std::size_t{png[at + 2]} << 8) | png[at + 3];
        if (std::equal(png.begin() + static_cast<std::ptrdiff_t>(at + 4),
                       png.begin() + static_cast<std::ptrdiff_t>(at + 8), "IDAT"))
            idat.insert(idat.end(), png.begin() + static_cast<std::ptrdiff_t>(at + 8),
                        png.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
        at += 12 + length;
    }
    z_stream z{};
    EXPECT_EQ(inflateInit(&z), Z_OK);
    std::vector<std::uint8_t> out(1 << 20), all;
    z.next_in = idat.data();
    z.avail_in = static_cast<uInt>(idat.size());
    int status = Z_OK;
    while (status == Z_OK) {
        z.next_out = out.data();
        z.avail_out = static_cast<uInt>(out.size());
        status = inflate(&z, Z_NO_FLUSH);
        all.insert(all.end(), out.data(), out.data() + (out.size() - z.avail_out));
    }
    inflateEnd(&z);
    EXPECT_EQ(status, Z_STREAM_END) << "zlib: " << (z.msg ? z.msg : "?");
    EXPECT_EQ(z.avail_in, 0u) << "bytes after the end of the zlib stream";
    return all;
}

TEST_F(PngWriter, OneThreadOrTwoWriteTheSameValidStream) {
    unsigned seed = 20;
    for (bool opaque : {true, false})
        for (auto [w, h] : {std::pair{1, 1}, {5, 2}, {3, 7}, {1280, 720}}) {
            const Image image = random_image(w, h, opaque, seed++);
            auto one = encode_png(image, 1), two = encode_png(image, 2);
            ASSERT_TRUE(one.ok() && two.ok());
            EXPECT_TRUE(*one == *two)
                << w << "x" << h << ": the bytes must not depend on the thread count";
            const std::vector<std::uint8_t> rows = inflate_idat(*one);
            const std::size_t stride = static_cast<std::size_t>(w) * (opaque ? 3 : 4) + 1;
            ASSERT_EQ(rows.size(), stride * static_cast<std::size_t>(h)) << w << "x" << h;
            for (int y = 0; y < h; ++y)
                EXPECT_EQ(rows[static_cast<std::size_t>(y) * stride], 1)
                    << "row " << y << ": filter Sub";
        }
}

TEST_F(PngWriter, AnInconsistentImageOrAMissingFolderWritesNothing) {
    Image bad{4, 4, std::vector<std::uint8_t>(10)};
    EXPECT_FALSE(encode_png(bad).ok());
    EXPECT_FALSE(write_png(bad, (dir / "bad.png").string()).ok());
    const Image good = random_image(8, 8, true, 3);
    auto r = write_png(good, (dir / "no-such-folder" / "x.png").string());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("there is no folder"), std::string::npos) << r.error().message;
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace attitude::render
