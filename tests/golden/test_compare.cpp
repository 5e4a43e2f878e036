// The golden comparison on synthetic images: each limit on its own, the size
// check, SSIM's known values, and the heat map's colours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "golden/compare.hpp"
#include "golden/golden.hpp"

namespace {

using attitude::golden::compare_images;
using attitude::golden::Tolerance;
using attitude::render::Image;

Image filled(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
    Image im;
    im.width = w, im.height = h;
    im.rgba.resize(static_cast<std::size_t>(w * h * 4));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = im.pixel(x, y);
            p[0] = r, p[1] = g, p[2] = b, p[3] = a;
        }
    return im;
}

// A deterministic pattern with structure at every scale SSIM looks at.
Image pattern(int w, int h) {
    Image im = filled(w, h, 0, 0, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = im.pixel(x, y);
            p[0] = static_cast<std::uint8_t>((x * 7 + y * 3) % 256);
            p[1] = static_cast<std::uint8_t>(((x / 4 + y / 4) % 2) * 200 + 20);
            p[2] = static_cast<std::uint8_t>((x * y) % 256);
        }
    return im;
}

TEST(GoldenCompare, IdenticalImagesPassWithSsimOne) {
    const Image a = pattern(64, 48);
    const auto c = compare_images(a, a, Tolerance{});
    EXPECT_TRUE(c.passed);
    EXPECT_EQ(c.differing_pixels, 0u);
    EXPECT_EQ(c.max_channel_difference, 0);
    EXPECT_DOUBLE_EQ(c.ssim, 1.0);
}

TEST(GoldenCompare, SizeMismatchFailsAndNamesBothSizes) {
    const auto c = compare_images(pattern(64, 48), pattern(48, 64), Tolerance{});
    EXPECT_FALSE(c.passed);
    EXPECT_FALSE(c.same_size);
    EXPECT_NE(c.summary.find("64x48"), std::string::npos) << c.summary;
    EXPECT_NE(c.summary.find("48x64"), std::string::npos) << c.summary;
}

TEST(GoldenCompare, PixelDiffersOnlyPastTheThreshold) {
    const Image a = filled(100, 100, 100, 100, 100);
    Image b = a;
    b.pixel(5, 5)[1] = 108;  // exactly the threshold: not differing
    b.pixel(6, 5)[2] = 109;  // one past it
    const Tolerance t{8, 1.0, 0.0};
    const auto c = compare_images(a, b, t);
    EXPECT_EQ(c.differing_pixels, 1u);
    EXPECT_EQ(c.max_channel_difference, 9);
    EXPECT_DOUBLE_EQ(c.differing_fraction, 1e-4);
}

TEST(GoldenCompare, AlphaCountsAsAChannel) {
    const Image a = filled(20, 20, 10, 20, 30, 255);
    Image b = a;
    b.pixel(3, 3)[3] = 0;  // same colour, now transparent
    const auto c = compare_images(a, b, Tolerance{8, 0.0, 0.0});
    EXPECT_EQ(c.differing_pixels, 1u);
    EXPECT_FALSE(c.passed);
}

TEST(GoldenCompare, FractionCapIsInclusive) {
    const Image a = filled(100, 10, 0, 0, 0);  // 1000 pixels
    Image b = a;
    b.pixel(0, 0)[0] = 255;  // 1 of 1000 differs: 0.001
    EXPECT_TRUE(compare_images(a, b, Tolerance{8, 0.001, 0.0}).passed);
    b.pixel(1, 0)[0] = 255;  // 2 of 1000
    const auto c = compare_images(a, b, Tolerance{8, 0.001, 0.0});
    EXPECT_FALSE(c.passed);
    EXPECT_NE(c.summary.find("MORE than the allowed"), std::string::npos) << c.summary;
}

TEST(GoldenCompare, SsimMinimumFailsABlurredImageThatNoPixelThresholdCatches) {
    // Every pixel within 8 of the original, yet the checkerboard's contrast is
    // gone: the per-pixel test passes, SSIM must not.
    Image a = filled(64, 64, 0, 0, 0);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const std::uint8_t v = ((x + y) % 2) ? 136 : 120;
            std::uint8_t* p = a.pixel(x, y);
            p[0] = p[1] = p[2] = v;
        }
    const Image b = filled(64, 64, 128, 128, 128);
    const auto c = compare_images(a, b, Tolerance{8, 0.0, 0.98});
    EXPECT_EQ(c.differing_pixels, 0u);
    EXPECT_LT(c.ssim, 0.98);
    EXPECT_FALSE(c.passed);
    EXPECT_NE(c.summary.find("BELOW the minimum"), std::string::npos) << c.summary;
}

TEST(GoldenCompare, SsimOfAConstantShiftIsTheLuminanceTerm) {
    // Two flat images: SSIM reduces to Wang et al.'s luminance term
    // (2 mx my + C1) / (mx^2 + my^2 + C1), the contrast-structure term being 1.
    const Image a = filled(40, 30, 100, 100, 100), b = filled(40, 30, 120, 120, 120);
    const double c1 = (0.01 * 255) * (0.01 * 255);
    const double expected = (2 * 100.0 * 120.0 + c1) / (100.0 * 100.0 + 120.0 * 120.0 + c1);
    EXPECT_NEAR(attitude::golden::ssim_luminance(a, b), expected, 1e-12);
}

TEST(GoldenCompare, SsimIsSymmetricAndDropsWithNoise) {
    const Image a = pattern(80, 60);
    Image b = a, c = a;
    unsigned seed = 12345;
    for (auto& v : b.rgba) {
        seed = seed * 1103515245u + 12345u;
        v = static_cast<std::uint8_t>(std::clamp(int(v) + int((seed >> 16) % 11) - 5, 0, 255));
    }
    for (auto& v : c.rgba) {
        seed = seed * 1103515245u + 12345u;
        v = static_cast<std::uint8_t>(std::clamp(int(v) + int((seed >> 16) % 61) - 30, 0, 255));
    }
    const double ab = attitude::golden::ssim_luminance(a, b),
                 ba = attitude::golden::ssim_luminance(b, a);
    EXPECT_NEAR(ab, ba, 1e-12);
    const double ac = attitude::golden::ssim_luminance(a, c);
    EXPECT_LT(ab, 1.0);
    EXPECT_LT(ac, ab);
}

TEST(GoldenCompare, SmallImagesUseOneWindow) {
    const Image a = pattern(8, 8);
    EXPECT_DOUBLE_EQ(attitude::golden::ssim_luminance(a, a), 1.0);
    const Image b = filled(8, 8, 0, 0, 0);
    EXPECT_LT(attitude::golden::ssim_luminance(a, b), 0.5);
}

TEST(GoldenCompare, HeatMapColoursBelowAndPastTheThreshold) {
    const Image a = filled(4, 1, 50, 50, 50);
    Image b = a;
    b.pixel(1, 0)[0] = 55;   // within 8: blue
    b.pixel(2, 0)[0] = 60;   // just past: yellow
    b.pixel(3, 0)[0] = 255;  // far past: red
    const Image m = attitude::golden::diff_heat_map(a, b, 8);
    ASSERT_EQ(m.width, 4);
    EXPECT_EQ(m.pixel(0, 0)[0], m.pixel(0, 0)[2]);  // grey
    EXPECT_LT(m.pixel(0, 0)[0], 50);                // and dimmed
    EXPECT_EQ(m.pixel(1, 0)[2], 255);
    EXPECT_EQ(m.pixel(2, 0)[0], 255);
    EXPECT_GT(m.pixel(2, 0)[1], 200);
    EXPECT_EQ(m.pixel(3, 0)[0], 255);
    EXPECT_LT(m.pixel(3, 0)[1], 60);
}

TEST(GoldenDriver, MesaVersionIsReadFromTheVersionStrings) {
    EXPECT_EQ(attitude::golden::mesa_version("4.5 (Core Profile) Mesa 22.3.6"), "22.3.6");
    EXPECT_EQ(attitude::golden::mesa_version("Vulkan 1.3.230, llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"),
              "22.3.6");
    EXPECT_EQ(attitude::golden::mesa_version("NVIDIA 535.1"), "");
}

TEST(GoldenDriver, ChangeIsReportedWithBothStrings) {
    attitude::golden::DriverRecord a{"OpenGL", "llvmpipe (LLVM 15.0.6, 256 bits)",
                                     "4.5 (Core Profile) Mesa 22.3.6", "EGL surfaceless", "22.3.6"};
    EXPECT_EQ(attitude::golden::driver_change(a, a), "");
    auto b = a;
    b.version = "4.5 (Core Profile) Mesa 23.1.0";
    b.mesa = "23.1.0";
    const std::string note = attitude::golden::driver_change(a, b);
    EXPECT_NE(note.find("driver changed since the golden was blessed"), std::string::npos);
    EXPECT_NE(note.find("22.3.6"), std::string::npos);
    EXPECT_NE(note.find("23.1.0"), std::string::npos);
}

TEST(GoldenFiles, NamesCarryFrameAndBackend) {
    using attitude::golden::Backend;
    EXPECT_EQ(attitude::golden::golden_file_name("gimbal-lock", 0, 1, Backend::Gl),
              "gimbal-lock.gl.png");
    EXPECT_EQ(attitude::golden::golden_file_name("flip", 3, 9, Backend::Vulkan),
              "flip-0003.vulkan.png");
    EXPECT_EQ(attitude::golden::driver_file_name("flip", Backend::Vulkan),
              "flip.vulkan.driver.json");
}

}  // namespace
