// The PNG writer (render/image.cpp) on images with every byte value: what
// stb_image reads back is what was written, opaque (written as RGB) and not
// (RGBA), at sizes whose rows are not a multiple of anything; the bytes depend
// only on the pixels; failures leave no file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "render/image.hpp"

namespace attitude::render {
namespace {

namespace fs = std::filesystem;

Image random_image(int w, int h, bool opaque, unsigned seed) {
    std::mt19937 rng(seed);
    Image image{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)};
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
            EXPECT_TRUE(back->rgba == image.rgba) << w << "x" << h << (opaque ? " opaque" : " with alpha");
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

TEST_F(PngWriter, AnInconsistentImageOrAMissingFolderWritesNothing) {
    Image bad{4, 4, std::vector<std::uint8_t>(10)};
    EXPECT_FALSE(encode_png(bad).ok());
    EXPECT_FALSE(write_png(bad, (dir / "bad.png").string()).ok());
    const Image good = random_image(8, 8, true, 3);
    auto r = write_png(good, (dir / "no-such-folder" / "x.png").string());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("cannot write"), std::string::npos) << r.error().message;
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace attitude::render
