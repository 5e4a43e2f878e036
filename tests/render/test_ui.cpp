// The viewer's panels (Device::draw_ui) on a headless device, one source for
// both backends: compiled twice, with ATTITUDE_TEST_ON_VULKAN 0 into
// attitude_gl_ui_tests (OpenGL on llvmpipe, ctest label "gl", suite GlUi)
// and 1 into attitude_vk_ui_tests (Vulkan on lavapipe under the validation
// layer, label "vulkan", suite VkUi). The same lists and the same expected
// pixels on both, so the two backends' panels agree: pixel positions from the
// top-left corner, sRGB vertex colours that read back as written, textures,
// per-command scissors, straight alpha blending in linear light, and
// viewports drawn before the panels left as they were.
//
// Map: the backend (device creation, the size limit's name) | helpers | the
// fixture (Vulkan: validation messages checked after each test) | the shared
// tests | OpenGL only: two devices on one thread | Vulkan only: validation
// on, the stream chunk, agreement with OpenGL.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "frame_painter.hpp"
#include "read_frame.hpp"
#include "render/device.hpp"

#ifndef ATTITUDE_TEST_ON_VULKAN
#error "ATTITUDE_TEST_ON_VULKAN must be 0 (OpenGL) or 1 (Vulkan): see tests/render/CMakeLists.txt"
#endif

namespace attitude::render {
namespace {

// ---- The backend --------------------------------------------------------
constexpr bool kOnVulkan = ATTITUDE_TEST_ON_VULKAN;
#if ATTITUDE_TEST_ON_VULKAN
#define UI_SUITE VkUi
Result<std::unique_ptr<Device>> create_device() {
    VulkanOptions options;
    options.validation = true;
    return create_vulkan_headless(options);
}
// What a refused frame size's message names.
constexpr const char* kFrameSizeLimit = "maxImageDimension2D";
#else
#define UI_SUITE GlUi
Result<std::unique_ptr<Device>> create_device() {
    return create_gl_headless();
}
constexpr const char* kFrameSizeLimit = "GL_MAX_RENDERBUFFER_SIZE";
#endif

// ---- Helpers --------------------------------------------------------------
constexpr int kWidth = 96, kHeight = 64;  // not square: a W/H mix-up shows
constexpr std::uint32_t rgba(int r, int g, int b, int a = 255) {
    return std::uint32_t(r) | std::uint32_t(g) << 8 | std::uint32_t(b) << 16 |
           std::uint32_t(a) << 24;
}
// The background, sRGB-encoded as people write colours, and as begin_frame
// wants it (linear).
constexpr int kBackground[3] = {40, 90, 160};
Color background_linear() {
    return srgb_to_linear(
        Color{kBackground[0] / 255.0f, kBackground[1] / 255.0f, kBackground[2] / 255.0f, 1.0f});
}
double decoded(int srgb) {  // IEC 61966-2-1
    const double c = srgb / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
int encoded(double linear) {
    const double c =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return int(std::lround(c * 255));
}

constexpr Rect kWholeFrame{0, 0, kWidth, kHeight};

// Quads, each its own command whose indices start at 0 (vertex_offset places
// them), as ImGui's draw lists do.
struct UiBuilder {
    UiDrawList list;
    void quad(float x0, float y0, float x1, float y1, std::uint32_t colour, int texture = -1,
              Rect clip = kWholeFrame) {
        UiCommand c;
        c.clip = clip;
        c.texture = texture;
        c.first_index = std::uint32_t(list.indices.size());
        c.index_count = 6;
        c.vertex_offset = std::uint32_t(list.vertices.size());
        list.vertices.push_back({x0, y0, 0, 0, colour});
        list.vertices.push_back({x1, y0, 1, 0, colour});
        list.vertices.push_back({x1, y1, 1, 1, colour});
        list.vertices.push_back({x0, y1, 0, 1, colour});
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
            list.indices.push_back(i);
        list.commands.push_back(c);
    }
};

class UI_SUITE : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        auto d = create_device();
        ASSERT_TRUE(d.ok()) << d.error().message;
        device_ = std::move(d).value().release();
    }
    static void TearDownTestSuite() {
        delete device_;
        device_ = nullptr;
    }
    void SetUp() override { ASSERT_NE(device_, nullptr); }
    // On Vulkan, each test's frames, pipelines and streamed buffers pass
    // validation: what the layer printed during the test fails it.
    void TearDown() override {
        if (!kOnVulkan || !device_) return;
        const auto messages = vulkan_validation_messages(*device_);
        for (std::size_t i = reported_; i < messages.size(); ++i)
            ADD_FAILURE() << messages[i];
        reported_ = messages.size();
    }
    static inline std::size_t reported_ = 0;

    static Image draw(const UiDrawList& ui, int samples = 1) {
        auto begun = device_->begin_frame(kWidth, kHeight, samples, background_linear());
        EXPECT_TRUE(begun.ok()) << begun.error().message;
        device_->draw_ui(ui);
        auto image = end_and_read(*device_);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
    // Every channel within `tolerance` of r, g, b, a.
    static ::testing::AssertionResult pixel_is(const Image& image, int x, int y, int r, int g,
                                               int b, int a = 255, int tolerance = 1) {
        if (image.width != kWidth || image.height != kHeight)
            return ::testing::AssertionFailure() << "no frame";
        const std::uint8_t* p = image.pixel(x, y);
        const int want[4] = {r, g, b, a};
        for (int c = 0; c < 4; ++c)
            if (std::abs(int(p[c]) - want[c]) > tolerance)
                return ::testing::AssertionFailure()
                       << "pixel (" << x << ", " << y << ") is " << int(p[0]) << "," << int(p[1])
                       << "," << int(p[2]) << "," << int(p[3]) << ", expected " << r << "," << g
                       << "," << b << "," << a << " +-" << tolerance;
        return ::testing::AssertionSuccess();
    }
    static ::testing::AssertionResult is_background(const Image& image, int x, int y) {
        return pixel_is(image, x, y, kBackground[0], kBackground[1], kBackground[2]);
    }
    // The uniforms tests' frame at 4 samples: one list plain, textured and
    // plain again, and a second list, textured then plain, drawn after it in
    // the same frame (draw_ui may be called any number of times); with
    // `green_over_the_first`, the second list ends with a green quad over
    // the first's top-left one.
    static Image draw_two_lists(bool green_over_the_first) {
        const std::uint8_t texels[] = {255, 0, 0,   255, 0,   255, 0,   255,
                                       0,   0, 255, 255, 128, 128, 128, 255};
        auto texture =
            device_->create_texture({2, 2, texels, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
        EXPECT_TRUE(texture.ok()) << texture.error().message;
        if (!texture.ok()) return Image{};
        UiBuilder first;
        first.quad(0, 0, 16, 16, rgba(200, 200, 200));
        first.quad(16, 0, 32, 16, rgba(255, 255, 255), *texture);
        first.quad(32, 0, 48, 16, rgba(200, 200, 200));
        UiBuilder second;
        second.quad(0, 32, 16, 48, rgba(255, 255, 255), *texture);
        second.quad(16, 32, 32, 48, rgba(90, 90, 90));
        if (green_over_the_first) second.quad(8, 8, 12, 12, rgba(10, 250, 10));
        auto begun = device_->begin_frame(kWidth, kHeight, 4, background_linear());
        EXPECT_TRUE(begun.ok()) << begun.error().message;
        if (!begun.ok()) return Image{};
        device_->draw_ui(first.list);
        device_->draw_ui(second.list);
        auto image = end_and_read(*device_);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
    static inline Device* device_ = nullptr;
};

// ---- The tests both backends run --------------------------------------------

// The background itself round-trips (the reference for every other check).
TEST_F(UI_SUITE, EmptyListLeavesTheBackground) {
    const Image image = draw({});
    EXPECT_TRUE(is_background(image, 0, 0));
    EXPECT_TRUE(is_background(image, kWidth - 1, kHeight - 1));
}

// #808080 is written by the UI as sRGB: decoded by ui.vert, encoded again by
// the sRGB target, it reads back 128. The quad covers the pixel centres from
// (8, 8) to (23, 23), counted from the top-left corner, at 1 and 4 samples.
TEST_F(UI_SUITE, UntexturedQuadKeepsItsSrgbColourAndPlace) {
    for (int samples : {1, 4}) {
        SCOPED_TRACE(samples);
        UiBuilder ui;
        ui.quad(8, 8, 24, 24, rgba(128, 128, 128));
        ui.quad(40, 30, 50, 40, rgba(200, 30, 90));
        const Image image = draw(ui.list, samples);
        EXPECT_TRUE(pixel_is(image, 16, 16, 128, 128, 128));
        EXPECT_TRUE(pixel_is(image, 8, 8, 128, 128, 128));
        EXPECT_TRUE(pixel_is(image, 23, 23, 128, 128, 128));
        EXPECT_TRUE(is_background(image, 7, 8));
        EXPECT_TRUE(is_background(image, 8, 7));
        EXPECT_TRUE(is_background(image, 24, 23));
        EXPECT_TRUE(is_background(image, 23, 24));
        EXPECT_TRUE(pixel_is(image, 45, 35, 200, 30, 90));
        EXPECT_TRUE(is_background(image, 45, 41));
    }
}

// A 2x2 texture (first row at v = 0, the top, as ImGui's font atlas is laid
// out), nearest filtering, modulated by the vertex colour.
TEST_F(UI_SUITE, TexturedQuadShowsItsTexture) {
    const std::uint8_t texels[] = {255, 0, 0,   255, 0,   255, 0,   255,   // top: red, green
                                   0,   0, 255, 255, 128, 128, 128, 255};  // bottom: blue, grey
    auto texture =
        device_->create_texture({2, 2, texels, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
    ASSERT_TRUE(texture.ok()) << texture.error().message;
    UiBuilder ui;
    ui.quad(32, 8, 48, 24, rgba(255, 255, 255), *texture);
    ui.quad(56, 8, 72, 24, rgba(128, 128, 128), *texture);
    const Image image = draw(ui.list);
    EXPECT_TRUE(pixel_is(image, 36, 12, 255, 0, 0));
    EXPECT_TRUE(pixel_is(image, 44, 12, 0, 255, 0));
    EXPECT_TRUE(pixel_is(image, 36, 20, 0, 0, 255));
    EXPECT_TRUE(pixel_is(image, 44, 20, 128, 128, 128));
    // Vertex colour times texture, on linear values: #808080 over the red
    // texel stays 128 in red; over the grey one it is 128's linear value squared.
    EXPECT_TRUE(pixel_is(image, 60, 12, 128, 0, 0));
    const int grey_squared = encoded(decoded(128) * decoded(128));
    EXPECT_TRUE(pixel_is(image, 68, 20, grey_squared, grey_squared, grey_squared));
    // The same list, the texture -1: colour only.
    ui.list.commands[0].texture = -1;
    const Image plain = draw(ui.list);
    EXPECT_TRUE(pixel_is(plain, 36, 12, 255, 255, 255));
    EXPECT_TRUE(pixel_is(plain, 44, 20, 255, 255, 255));
}

// The scissor is top-left based like everything else in the list: a band
// across the bottom half shows only inside (10, 40) + 30 x 12.
TEST_F(UI_SUITE, ScissorClipsACommand) {
    UiBuilder ui;
    ui.quad(0, 32, kWidth, kHeight, rgba(250, 250, 0), -1, Rect{10, 40, 30, 12});
    const Image image = draw(ui.list);
    EXPECT_TRUE(pixel_is(image, 10, 40, 250, 250, 0));
    EXPECT_TRUE(pixel_is(image, 39, 51, 250, 250, 0));
    EXPECT_TRUE(pixel_is(image, 25, 45, 250, 250, 0));
    EXPECT_TRUE(is_background(image, 9, 40));
    EXPECT_TRUE(is_background(image, 40, 51));
    EXPECT_TRUE(is_background(image, 20, 39));
    EXPECT_TRUE(is_background(image, 20, 52));
    EXPECT_TRUE(is_background(image, 60, 60));
    // A scissor reaching past the frame is clamped, not an error.
    UiBuilder wide;
    wide.quad(0, 0, kWidth, kHeight, rgba(250, 250, 0), -1, Rect{-20, -20, 400, 400});
    const Image all = draw(wide.list);
    EXPECT_TRUE(pixel_is(all, 0, 0, 250, 250, 0));
    EXPECT_TRUE(pixel_is(all, kWidth - 1, kHeight - 1, 250, 250, 0));
}

// Straight alpha: out = a src + (1 - a) dst, on linear values (the target
// is sRGB); the frame stays opaque (alpha: one, one minus source alpha).
TEST_F(UI_SUITE, AlphaBlendsOverTheBackground) {
    UiBuilder ui;
    ui.quad(20, 20, 60, 50, rgba(255, 0, 0, 128));
    ui.quad(64, 20, 90, 50, rgba(255, 255, 255, 64));
    const Image image = draw(ui.list);
    const double a = 128 / 255.0;
    const auto mix = [](double alpha, int src, int dst) {
        return encoded(alpha * decoded(src) + (1 - alpha) * decoded(dst));
    };
    EXPECT_TRUE(pixel_is(image, 40, 35, mix(a, 255, kBackground[0]), mix(a, 0, kBackground[1]),
                         mix(a, 0, kBackground[2])));
    const double b = 64 / 255.0;
    EXPECT_TRUE(pixel_is(image, 77, 35, mix(b, 255, kBackground[0]), mix(b, 255, kBackground[1]),
                         mix(b, 255, kBackground[2])));
    EXPECT_TRUE(is_background(image, 40, 10));
}

// What the viewports drew stays, except where a panel lies over it; the UI
// covers the whole frame even though the last viewport was the right half.
TEST_F(UI_SUITE, UiAfterViewportsLeavesThemAlone) {
    const GeometryId fill = device_->create_geometry(Topology::Triangles);
    const auto colour_fill = [&](Color c) {
        std::vector<LineVertex> v;
        for (const auto& p :
             {std::array<float, 2>{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}})
            v.push_back(LineVertex{{p[0], p[1], 0.5f}, {c.r, c.g, c.b, c.a}});
        device_->update_geometry(fill, v);
    };
    DrawUniforms u;
    u.object_to_world = u.world_to_eye = u.eye_to_clip =
        u.normal_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const auto frame = [&](const UiDrawList* ui) {
        auto begun = device_->begin_frame(kWidth, kHeight, 4, background_linear());
        EXPECT_TRUE(begun.ok());
        device_->set_viewport(Rect{0, 0, 48, 32});
        colour_fill({0.8f, 0.1f, 0.1f, 1});
        device_->draw_geometry(fill, u, DrawState{});
        device_->set_viewport(Rect{48, 32, 48, 32});
        colour_fill({0.1f, 0.6f, 0.1f, 1});
        device_->draw_geometry(fill, u, DrawState{});
        if (ui) device_->draw_ui(*ui);
        auto image = end_and_read(*device_);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    };
    const Image without = frame(nullptr);
    UiBuilder ui;
    ui.quad(40, 4, 56, 12, rgba(10, 20, 250));    // over the top-left viewport and the background
    ui.quad(2, 50, 12, 60, rgba(250, 250, 250));  // outside both viewports
    const Image with = frame(&ui.list);
    ASSERT_EQ(with.width, kWidth);
    ASSERT_EQ(without.width, kWidth);
    const auto in_quad = [](int x, int y) {
        return (x >= 40 && x < 56 && y >= 4 && y < 12) || (x >= 2 && x < 12 && y >= 50 && y < 60);
    };
    int changed_elsewhere = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            if (!in_quad(x, y) && std::memcmp(with.pixel(x, y), without.pixel(x, y), 4) != 0)
                ++changed_elsewhere;
    EXPECT_EQ(changed_elsewhere, 0);
    EXPECT_TRUE(pixel_is(with, 44, 8, 10, 20, 250));
    EXPECT_TRUE(pixel_is(with, 52, 8, 10, 20, 250));
    EXPECT_TRUE(pixel_is(with, 6, 55, 250, 250, 250));
    // Nothing of the UI stays behind (scissor, blending, program, buffers):
    // the same frame without it again has the UI-less frame's very bytes.
    const Image after = frame(nullptr);
    EXPECT_EQ(after.rgba, without.rgba) << "state left by draw_ui changed the next frame";
    // The viewports really drew (red top-left, green bottom-right).
    EXPECT_GT(without.pixel(10, 10)[0], 200);
    EXPECT_GT(without.pixel(80, 50)[1], 150);
    EXPECT_TRUE(is_background(without, 80, 10));
}

// set_viewport leaves depth 1.0 inside its rectangle: where an earlier
// viewport of the frame wrote depth, it clears (the devices skip the clear
// where nothing was written yet, render/depth_rects.hpp). A far green quad in
// a viewport that overlaps a near red one shows in the overlap only if the
// red one's depth was cleared there.
TEST_F(UI_SUITE, SetViewportClearsDepthWhereTheFrameDrewBefore) {
    const GeometryId fill = device_->create_geometry(Topology::Triangles);
    const auto quad = [&](Color c, float z) {
        std::vector<LineVertex> v;
        for (const auto& p :
             {std::array<float, 2>{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}})
            v.push_back(LineVertex{{p[0], p[1], z}, {c.r, c.g, c.b, c.a}});
        device_->update_geometry(fill, v);
    };
    DrawUniforms u;
    u.object_to_world = u.world_to_eye = u.eye_to_clip =
        u.normal_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    ASSERT_TRUE(device_->begin_frame(kWidth, kHeight, 4, background_linear()).ok());
    device_->set_viewport(Rect{0, 0, 64, kHeight});
    quad({0.8f, 0.1f, 0.1f, 1}, 0.2f);  // near
    device_->draw_geometry(fill, u, DrawState{});
    device_->set_viewport(Rect{32, 0, 64, kHeight});  // overlaps x 32..63
    quad({0.1f, 0.6f, 0.1f, 1}, 0.8f);                // far
    device_->draw_geometry(fill, u, DrawState{});
    auto image = end_and_read(*device_);
    ASSERT_TRUE(image.ok()) << image.error().message;
    const std::uint8_t* only_red = image->pixel(16, 32);
    const std::uint8_t* overlap = image->pixel(48, 32);
    const std::uint8_t* only_green = image->pixel(80, 32);
    EXPECT_GT(only_red[0], 200);
    EXPECT_GT(only_green[1], 150);
    EXPECT_GT(overlap[1], 150)
        << "the far quad is hidden in the overlap: set_viewport did not clear depth there";
    EXPECT_LT(overlap[0], 100);
}

// The streamed buffer grows for a longer list and a short one after it
// leaves nothing of the long one behind.
TEST_F(UI_SUITE, BufferGrowsAndShrinks) {
    UiBuilder one;
    one.quad(0, 0, 4, 4, rgba(250, 0, 0));
    EXPECT_TRUE(pixel_is(draw(one.list), 1, 1, 250, 0, 0));
    UiBuilder many;  // 24 x 16 quads of 4 x 4 pixels, each its own colour
    for (int j = 0; j < kHeight / 4; ++j)
        for (int i = 0; i < kWidth / 4; ++i)
            many.quad(float(4 * i), float(4 * j), float(4 * i + 4), float(4 * j + 4),
                      rgba(10 * i, 15 * j, 200));
    // Past one streamed chunk (1 MiB on Vulkan): vertices no command uses,
    // 1.2 MB of them, after the quads'.
    many.list.vertices.resize(many.list.vertices.size() + 60000,
                              UiVertex{-10, -10, 0, 0, rgba(255, 0, 255)});
    ASSERT_GT(many.list.vertices.size() * sizeof(UiVertex), std::size_t{1} << 20);
    const Image image = draw(many.list);
    for (int j = 0; j < kHeight / 4; ++j)
        for (int i = 0; i < kWidth / 4; ++i)
            ASSERT_TRUE(pixel_is(image, 4 * i + 2, 4 * j + 2, 10 * i, 15 * j, 200));
    const Image again = draw(one.list);
    EXPECT_TRUE(pixel_is(again, 1, 1, 250, 0, 0));
    EXPECT_TRUE(is_background(again, 50, 50));
}

// A command that reaches past the index or vertex list is skipped, not
// read out of bounds; the others still draw.
TEST_F(UI_SUITE, CommandPastTheListIsSkipped) {
    UiBuilder ui;
    ui.quad(0, 0, 10, 10, rgba(250, 0, 0));
    ui.quad(20, 0, 30, 10, rgba(0, 250, 0));
    ui.quad(40, 0, 50, 10, rgba(0, 0, 250));
    ui.quad(50, 0, 60, 10, rgba(250, 250, 0));
    ui.quad(60, 0, 70, 10, rgba(250, 0, 250));
    ui.quad(70, 0, 80, 10, rgba(0, 250, 250));
    ui.quad(80, 0, 90, 10, rgba(250, 250, 250));
    ui.quad(0, 20, 10, 30, rgba(250, 120, 0));
    ui.list.commands[0].index_count = 600;
    ui.list.commands[1].vertex_offset = 1000;
    ui.list.commands[3].first_index = std::uint32_t(ui.list.indices.size()) + 6;  // past the end
    ui.list.commands[4].first_index = 0xFFFFFFFFu;  // first + count wraps in 32 bits
    ui.list.commands[4].index_count = 2;
    ui.list.commands[5].clip = Rect{70, 0, -10, 10};  // negative width
    ui.list.commands[6].clip = Rect{80, 0, std::numeric_limits<int>::max(), 10};
    ui.list.commands[7].clip =
        Rect{0, 20, std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    const Image image = draw(ui.list);
    EXPECT_TRUE(is_background(image, 5, 5));
    EXPECT_TRUE(is_background(image, 25, 5));
    EXPECT_TRUE(pixel_is(image, 45, 5, 0, 0, 250));
    EXPECT_TRUE(is_background(image, 55, 5));
    EXPECT_TRUE(is_background(image, 65, 5));
    EXPECT_TRUE(is_background(image, 75, 5));
    EXPECT_TRUE(pixel_is(image, 85, 5, 250, 250, 250));
    EXPECT_TRUE(pixel_is(image, 5, 25, 250, 120, 0));
}

// A frame of no size, or larger than the driver's limits, is refused every
// time it is asked for (the failed size is not remembered as made), with a
// message naming the limit; the next good frame draws.
TEST_F(UI_SUITE, ABadFrameSizeFailsEveryTimeAndTheNextGoodOneDraws) {
    const std::pair<int, int> bad[] = {{0, 0}, {-5, 10}, {1 << 20, 16}, {16, 1 << 20}};
    for (auto [w, h] : bad) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        for (int attempt = 0; attempt < 2; ++attempt) {
            auto begun = device_->begin_frame(w, h, 1, background_linear());
            EXPECT_FALSE(begun.ok()) << "attempt " << attempt;
            if (begun.ok()) {
                (void)device_->end_frame();
                continue;
            }
            if (w > 0 && h > 0) {
                EXPECT_NE(begun.error().message.find(kFrameSizeLimit), std::string::npos)
                    << begun.error().message;
            }
        }
    }
    UiBuilder ui;
    ui.quad(8, 8, 24, 24, rgba(128, 128, 128));
    const Image image = draw(ui.list);
    EXPECT_TRUE(pixel_is(image, 16, 16, 128, 128, 128));
    EXPECT_TRUE(is_background(image, 40, 40));
}

// Sizes and positions near INT_MAX, and negative sizes, in clip rects and
// viewports: no overflow, nothing drawn outside what the rect covers of the
// frame, no driver error.
TEST_F(UI_SUITE, HugeAndNegativeRectsDrawNothingOutside) {
    constexpr int kMax = std::numeric_limits<int>::max(), kMin = std::numeric_limits<int>::min();
    UiBuilder ui;
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 250, 0), -1,
            Rect{48, 32, kMax, kMax});  // the bottom-right quarter
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 0, 0), -1, Rect{10, 10, -20, 30});
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 0, 0), -1, Rect{10, 10, 30, -20});
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 0, 0), -1, Rect{kMax, kMax, kMax, kMax});
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 0, 0), -1,
            Rect{kMin, 0, kMax, kHeight});  // ends at x = -1
    ui.quad(0, 0, kWidth, kHeight, rgba(250, 0, 0), -1, Rect{kMin, kMin, kMax, kMax});
    const Image image = draw(ui.list);
    ASSERT_EQ(image.width, kWidth);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const bool inside = x >= 48 && y >= 32;
            ASSERT_TRUE(inside ? pixel_is(image, x, y, 250, 250, 0) : is_background(image, x, y));
        }

    // Viewports: one reaching to INT_MAX (its top-left corner stays at
    // (48, 32)), then ones with negative sizes, which draw nothing.
    const GeometryId fill = device_->create_geometry(Topology::Triangles);
    DrawUniforms u;
    u.object_to_world = u.world_to_eye = u.eye_to_clip =
        u.normal_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const auto colour_fill = [&](Color c) {
        std::vector<LineVertex> v;
        for (const auto& p :
             {std::array<float, 2>{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}})
            v.push_back(LineVertex{{p[0], p[1], 0.5f}, {c.r, c.g, c.b, c.a}});
        device_->update_geometry(fill, v);
    };
    ASSERT_TRUE(device_->begin_frame(kWidth, kHeight, 1, background_linear()).ok());
    device_->set_viewport(Rect{48, 32, kMax, kMax});
    colour_fill({0.8f, 0.1f, 0.1f, 1});
    device_->draw_geometry(fill, u, DrawState{});
    colour_fill({0.1f, 0.8f, 0.1f, 1});
    for (Rect r : {Rect{10, 10, -5, 20}, Rect{0, 0, 20, -1}, Rect{kMin, kMin, -1, -1},
                   Rect{kMax, kMax, kMax, kMax}}) {
        device_->set_viewport(r);
        device_->draw_geometry(fill, u, DrawState{});
    }
    auto framed = end_and_read(*device_);
    ASSERT_TRUE(framed.ok()) << framed.error().message;
    int red = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const std::uint8_t* p = framed->pixel(x, y);
            ASSERT_LT(p[1], 200) << "green at (" << x << ", " << y << "): an empty viewport drew";
            if (x < 48 || y < 32)
                ASSERT_TRUE(is_background(*framed, x, y));
            else if (p[0] > 200)
                ++red;
        }
    // The huge viewport's top-left corner is at (48, 32): red reaches there.
    EXPECT_GT(framed->pixel(48, 32)[0], 200);
    EXPECT_GT(red, 0);
}

// Each command's uniforms are its own: plain, textured and plain again in
// one list, and a second list drawn in the same frame (draw_ui may be called
// any number of times), each keeps its own texture switch.
TEST_F(UI_SUITE, EveryCommandKeepsItsOwnUniformsOverTwoLists) {
    const Image image = draw_two_lists(true);
    ASSERT_EQ(image.width, kWidth);
    EXPECT_TRUE(pixel_is(image, 4, 4, 200, 200, 200));
    EXPECT_TRUE(pixel_is(image, 10, 10, 10, 250, 10));
    EXPECT_TRUE(pixel_is(image, 20, 4, 255, 0, 0));
    EXPECT_TRUE(pixel_is(image, 28, 12, 128, 128, 128));
    EXPECT_TRUE(pixel_is(image, 40, 8, 200, 200, 200));
    EXPECT_TRUE(pixel_is(image, 4, 36, 255, 0, 0));
    EXPECT_TRUE(pixel_is(image, 12, 44, 128, 128, 128));
    EXPECT_TRUE(pixel_is(image, 24, 40, 90, 90, 90));
}

#if !ATTITUDE_TEST_ON_VULKAN
// ---- OpenGL only ------------------------------------------------------------

// Two headless GL devices on one thread share EGL's display: each makes its
// own context current at every call, and destroying one leaves the other's
// context current-able and its display initialised. Interleaved, and after
// one is gone, both draw what one device alone draws.
Image textured_frame(Device& device) {
    const std::uint8_t texels[] = {255, 0, 0,   255, 0,   255, 0,   255,
                                   0,   0, 255, 255, 128, 128, 128, 255};
    auto texture =
        device.create_texture({2, 2, texels, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
    EXPECT_TRUE(texture.ok()) << texture.error().message;
    UiBuilder ui;
    ui.quad(8, 8, 40, 40, rgba(255, 255, 255), texture.ok() ? *texture : -1);
    ui.quad(30, 20, 90, 60, rgba(20, 200, 90, 128));
    auto begun = device.begin_frame(kWidth, kHeight, 4, background_linear());
    EXPECT_TRUE(begun.ok()) << begun.error().message;
    device.draw_ui(ui.list);
    auto image = end_and_read(device);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image{};
}

TEST(GlDevices, TwoOnOneThreadDrawWhatOneDraws) {
    Image alone;
    {
        auto only = create_gl_headless();
        ASSERT_TRUE(only.ok()) << only.error().message;
        alone = textured_frame(**only);
    }
    ASSERT_EQ(alone.width, kWidth);
    auto a = create_gl_headless();
    ASSERT_TRUE(a.ok()) << a.error().message;
    auto b = create_gl_headless();  // made after a: its context is the current one now
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(textured_frame(**a).rgba, alone.rgba) << "a, with b made after it";
    EXPECT_EQ(textured_frame(**b).rgba, alone.rgba) << "b";
    EXPECT_EQ(textured_frame(**a).rgba, alone.rgba) << "a again, after b drew";
    b.value().reset();
    EXPECT_EQ(textured_frame(**a).rgba, alone.rgba) << "a, after b was destroyed";
    // And a device made after that one went, with a still alive.
    auto c = create_gl_headless();
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(textured_frame(**c).rgba, alone.rgba) << "c";
    EXPECT_EQ(textured_frame(**a).rgba, alone.rgba) << "a, beside c";
}
#endif  // OpenGL only

#if ATTITUDE_TEST_ON_VULKAN
// ---- Vulkan only ------------------------------------------------------------

// The validation layer is really on: the layer reports (checked by every
// test's TearDown) come from a device that validates.
TEST_F(UI_SUITE, ValidationIsOn) {
    EXPECT_NE(device_->info().context.find("validation on"), std::string::npos)
        << device_->info().context;
}

// Each command's uniforms have their own slot in the frame's stream: plain,
// textured and plain again in one list, and a second list drawn in the same
// frame, each keeps its own texture switch.
TEST_F(UI_SUITE, EveryCommandKeepsItsOwnUniforms) {
    const Image image = draw_two_lists(false);
    ASSERT_EQ(image.width, kWidth);
    EXPECT_TRUE(pixel_is(image, 8, 8, 200, 200, 200));
    EXPECT_TRUE(pixel_is(image, 20, 4, 255, 0, 0));
    EXPECT_TRUE(pixel_is(image, 28, 12, 128, 128, 128));
    EXPECT_TRUE(pixel_is(image, 40, 8, 200, 200, 200));
    EXPECT_TRUE(pixel_is(image, 4, 36, 255, 0, 0));
    EXPECT_TRUE(pixel_is(image, 12, 44, 128, 128, 128));
    EXPECT_TRUE(pixel_is(image, 24, 40, 90, 90, 90));
}

// A list larger than one stream chunk (1 MiB): 30000 quads, 2.4 MB of
// vertices, in one command; they overlap, and the last one drawn shows.
TEST_F(UI_SUITE, AListLargerThanAStreamChunk) {
    UiDrawList list;
    constexpr int kQuads = 30000;
    for (int q = 0; q < kQuads; ++q) {
        const std::uint32_t c = q == kQuads - 1 ? rgba(20, 220, 120) : rgba(q % 256, 0, 0);
        const auto base = std::uint32_t(list.vertices.size());
        list.vertices.push_back({10, 10, 0, 0, c});
        list.vertices.push_back({40, 10, 0, 0, c});
        list.vertices.push_back({40, 40, 0, 0, c});
        list.vertices.push_back({10, 40, 0, 0, c});
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
            list.indices.push_back(base + i);
    }
    list.commands.push_back(UiCommand{kWholeFrame, -1, 0, std::uint32_t(list.indices.size()), 0});
    const Image image = draw(list);
    EXPECT_TRUE(pixel_is(image, 25, 25, 20, 220, 120));
    EXPECT_TRUE(is_background(image, 50, 50));
}

// The same list on OpenGL and on Vulkan: a texture, alpha, a scissor, a
// triangle with edges across pixels, 1 sample. Measured on Mesa 22.3
// (llvmpipe for GL, lavapipe for Vulkan): identical, byte for byte, so the
// tolerance is 0. At 4 samples they are not: 146 pixels differ, the
// triangle's edge pixels by up to 52 (the drivers' coverage differs) and a
// 1-pixel ring around the scissor rect by up to 127 (lavapipe lets the
// ring's outer samples through, half covered; llvmpipe's GL does not), so
// the comparison is made at 1 sample.
TEST_F(UI_SUITE, DrawsWhatOpenGLDraws) {
    auto gl = create_gl_headless();
    ASSERT_TRUE(gl.ok()) << gl.error().message;
    const std::uint8_t texels[] = {255, 0, 0,   255, 0,   255, 0,   255,
                                   0,   0, 255, 255, 128, 128, 128, 255};
    const auto list = [&](Device& d) {
        auto texture = d.create_texture({2, 2, texels, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
        EXPECT_TRUE(texture.ok()) << texture.error().message;
        UiBuilder ui;
        ui.quad(4, 4, 40, 36, rgba(255, 255, 255), texture.ok() ? *texture : -1);
        ui.quad(20, 10, 70, 50, rgba(200, 30, 90, 140));
        ui.quad(0, 40, kWidth, kHeight, rgba(250, 250, 0, 200), -1, Rect{30, 44, 50, 12});
        // A triangle with edges across pixels: coverage and blending at 4 samples.
        const auto base = std::uint32_t(ui.list.vertices.size());
        ui.list.vertices.push_back({50.3f, 2.7f, 0, 0, rgba(10, 20, 250, 220)});
        ui.list.vertices.push_back({93.1f, 30.2f, 0, 0, rgba(10, 250, 20, 220)});
        ui.list.vertices.push_back({61.6f, 60.9f, 0, 0, rgba(250, 20, 10, 220)});
        const auto first = std::uint32_t(ui.list.indices.size());
        for (std::uint32_t i : {0u, 1u, 2u})
            ui.list.indices.push_back(i);
        ui.list.commands.push_back(UiCommand{kWholeFrame, -1, first, 3, base});
        return ui.list;
    };
    const auto render = [&](Device& d) {
        const UiDrawList ui = list(d);
        auto begun = d.begin_frame(kWidth, kHeight, 1, background_linear());
        EXPECT_TRUE(begun.ok()) << begun.error().message;
        d.draw_ui(ui);
        auto image = end_and_read(d);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    };
    const Image on_gl = render(**gl);
    const Image on_vk = render(*device_);
    ASSERT_EQ(on_gl.width, kWidth);
    ASSERT_EQ(on_vk.width, kWidth);
    int different = 0, largest = 0;
    for (std::size_t i = 0; i < on_gl.rgba.size(); i += 4) {
        int here = 0;
        for (std::size_t c = 0; c < 4; ++c)
            here = std::max(here, std::abs(int(on_gl.rgba[i + c]) - int(on_vk.rgba[i + c])));
        largest = std::max(largest, here);
        if (here) ++different;
    }
    std::cout << "GL vs Vulkan UI: " << different << " pixels differ, by at most " << largest
              << "\n";
    EXPECT_EQ(different, 0) << "by at most " << largest;
    // Not two empty frames: the panels are there.
    EXPECT_TRUE(pixel_is(on_vk, 8, 8, 255, 0, 0));
    EXPECT_FALSE(is_background(on_vk, 40, 50));
}
#endif  // Vulkan only

}  // namespace
}  // namespace attitude::render
