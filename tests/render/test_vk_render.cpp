// Headless Vulkan on Mesa (lavapipe), what only Vulkan has: the device is
// lavapipe and is chosen by name, the loader opens no other driver, sRGB
// textures with glTF's texcoord origin, a frame under the validation layer,
// and agreement with the OpenGL backend (both devices at once). ctest label
// "vulkan". The checks both backends share (the GPU runs the library's
// pipeline, the y convention, the keys where they belong, winding, depth,
// MSAA, transparency, determinism) are test_render.cpp's, run on Vulkan as
// Backends/Render.<check>/vulkan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "backends.hpp"
#include "read_frame.hpp"

namespace attitude::render {
namespace {

class Vk : public ::testing::Test {
  protected:
    static void TearDownTestSuite() { headless_.reset(); }
    void SetUp() override {
        if (!headless_) headless_ = Headless::open(Backend::Vulkan);
        ASSERT_NE(headless_, nullptr) << "no Vulkan device";
    }
    // Debug builds run every test here under the validation layer: a message
    // fails the test that caused it.
    void TearDown() override {
        if (headless_) headless_->report_validation_messages();
    }
    static Device& device() { return *headless_->device; }
    static inline std::unique_ptr<Headless> headless_;
};

TEST_F(Vk, DeviceIsLavapipe) {
    const DeviceInfo& i = device().info();
    EXPECT_EQ(i.api, "Vulkan");
    EXPECT_NE(i.renderer.find("llvmpipe"), std::string::npos) << i.renderer;
    std::cout << "renderer: " << i.renderer << " | " << i.version << " | " << i.context << "\n";
}

TEST(VkCreate, AnUnknownDeviceNameListsTheDevices) {
    auto d = create_vulkan_headless({"no-such-gpu", false});
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("no-such-gpu"), std::string::npos) << d.error().message;
    EXPECT_NE(d.error().message.find("llvmpipe"), std::string::npos) << d.error().message;
}

TEST(VkCreate, ADeviceIsChosenByAnySubstringOfItsName) {
    auto d = create_vulkan_headless({"LLVMPIPE", false});
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_NE((*d)->info().renderer.find("llvmpipe"), std::string::npos);
}

// The libraries of this process whose file name contains `part`
// (/proc/self/maps), e.g. other Vulkan drivers than lavapipe.
std::set<std::string> mapped_libraries(const std::string& part) {
    std::set<std::string> found;
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) {
        const auto slash = line.rfind('/');
        if (slash != std::string::npos && line.find(part, slash) != std::string::npos)
            found.insert(line.substr(slash + 1));
    }
    return found;
}

// The default headless device is lavapipe, found with the loader pointed at
// lavapipe's manifest alone: no other driver is opened, and the variable that
// did it is gone again afterwards. A user's own driver variable is obeyed.
TEST(VkCreate, TheDefaultDeviceOpensNoOtherDriverAndLeavesTheEnvironmentAlone) {
    if (std::getenv("VK_DRIVER_FILES") || std::getenv("VK_ICD_FILENAMES") ||
        std::getenv("VK_ADD_DRIVER_FILES"))
        GTEST_SKIP() << "the environment names Vulkan drivers already";
    auto d = create_vulkan_headless();
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_NE((*d)->info().renderer.find("llvmpipe"), std::string::npos);
    EXPECT_EQ(std::getenv("VK_DRIVER_FILES"), nullptr);
    std::set<std::string> drivers = mapped_libraries("libvulkan_");
    drivers.erase("libvulkan_lvp.so");
    EXPECT_TRUE(drivers.empty()) << "other drivers were opened: " << *drivers.begin();
}

TEST(VkCreate, AUsersDriverVariableIsObeyed) {
    if (std::getenv("VK_DRIVER_FILES")) GTEST_SKIP() << "VK_DRIVER_FILES is set already";
    setenv("VK_DRIVER_FILES", "/nonexistent/no_icd.json", 1);
    auto d = create_vulkan_headless();
    unsetenv("VK_DRIVER_FILES");
    ASSERT_FALSE(d.ok()) << "a device was made although VK_DRIVER_FILES names no driver";
    EXPECT_NE(d.error().message.find("VK_DRIVER_FILES=/nonexistent/no_icd.json"), std::string::npos)
        << d.error().message;
}

// A 2x2 sRGB texture, nearest and clamped, on a screen-filling quad: the
// texels come back as they went in (sRGB decode on sampling, encode on store).
MeshUpload textured_quad(TextureId texture) {
    MeshUpload up;
    up.vertices = {{{-1, -1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 1}},
                   {{1, -1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {1, 1}},
                   {{1, 1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {1, 0}},
                   {{-1, 1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}}};
    up.indices = {0, 1, 2, 0, 2, 3};
    up.parts = {MeshPart{0, 6, {1, 1, 1, 1}, texture, false, true}};
    return up;
}
constexpr std::uint8_t kTexels[16] = {200, 30, 30,  255, 30,  200, 30,  255,
                                      30,  30, 200, 255, 240, 240, 240, 255};

Image draw_textured(Device& d, bool nearest) {
    auto tex = d.create_texture({2, 2, kTexels, Wrap::ClampToEdge, Wrap::ClampToEdge, nearest});
    EXPECT_TRUE(tex.ok()) << tex.error().message;
    auto mesh = d.create_mesh(textured_quad(*tex));
    EXPECT_TRUE(mesh.ok());
    FrameSpec s = make_spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    EXPECT_TRUE(d.begin_frame(64, 64, 1, {0, 0, 0, 1}).ok());
    d.set_viewport({0, 0, 64, 64});
    d.draw_mesh(
        *mesh, draw_uniforms(StageMatrices{}, s),
        DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false});
    auto image = end_and_read(d);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image{};
}

TEST_F(Vk, TexturesAreSrgbAndTexcoordZeroIsTheTopRow) {
    const Image image = draw_textured(device(), true);
    const auto expect_texel = [&](int x, int y, int texel) {
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(image.pixel(x, y)[c], kTexels[4 * texel + c], 1)
                << x << "," << y << " channel " << c;
    };
    expect_texel(16, 16, 0);  // texcoord (0, 0) at the top left, as glTF has it
    expect_texel(48, 16, 1);
    expect_texel(16, 48, 2);
    expect_texel(48, 48, 3);
    const Image smooth = draw_textured(device(), false);
    EXPECT_GT(differing(image, smooth, 8), 100) << "linear filtering blends the texels";
}

// Every Vulkan call of a frame with every feature in it (MSAA and not, all
// pipeline variants the frame uses, overlays, text, textures, the capture)
// under VK_LAYER_KHRONOS_validation: no message at all.
TEST(VkValidation, AFullFrameReportsNothing) {
    auto d = create_vulkan_headless({"", true});
    ASSERT_TRUE(d.ok()) << d.error().message;
    Device& device = **d;
    EXPECT_NE(device.info().context.find("validation"), std::string::npos) << device.info().context;
    const model::Model model = load_aircraft();
    auto f = FramePainter::create(device, model);
    ASSERT_TRUE(f.ok()) << f.error().message;
    FrameSpec s = make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    s.overlays.ground_grid = true;
    for (int samples : {4, 1}) {
        s.samples = samples;
        auto image = f->render(s);
        ASSERT_TRUE(image.ok()) << image.error().message;
    }
    s.layout = Layout::Grid;
    s.ts = {0, 0.5, 1};
    s.transparent = true;
    ASSERT_TRUE(f->render(s).ok());
    draw_textured(device, false);
    draw_textured(device, true);
    auto mesh = device.create_mesh(triangle({0, 0, 1, 1, 0, 1, 0, 1, 1}));
    ASSERT_TRUE(mesh.ok());
    auto clip = device.capture_clip_positions(*mesh, draw_uniforms(StageMatrices{}, s));
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    const auto messages = vulkan_validation_messages(device);
    for (const auto& m : messages)
        ADD_FAILURE() << m;
    EXPECT_TRUE(messages.empty());
}

// The two backends draw the same frame from the same matrices: same GLSL,
// same matrices, same llvmpipe rasteriser behind both on Mesa.
//
// Measured on Mesa 22.3.6 (llvmpipe/lavapipe, LLVM 15), 320x180, gimbal-lock
// keys, five methods, labels and overlays on, 4 samples: max channel
// difference 148, 1513 pixels (2.6%) differ by more than 8, mean per-pixel
// max-channel difference 0.88, and pixels away from edges (3x3 flat within 2
// in both images) differ by at most 0 (1 at 640x360 and 1600x900). With one
// sample and no line overlays the two are bit-identical. The differences are
// at edges only and have two causes:
//   - MSAA: llvmpipe has one 4x sample pattern in memory coordinates; GL
//     stores the image bottom row first, Vulkan top row first, so relative
//     to the picture GL's pattern is the vertical mirror of Vulkan's and an
//     edge pixel can cover one sample more or less (one sample of a full
//     contrast edge is 1/4 linear, about 137 of 255 in sRGB). Rendering
//     Vulkan upside down and flipping the read-back (not what the SPEC's one
//     y convention wants) makes 4x MSAA frames agree to within 10.
//   - lines: GL's and Vulkan's line rasterisation rules differ; a 1-pixel
//     line can land one pixel over (up to 230 at 1 sample).
// So the maximum difference is not a useful bound; the tolerances are:
// edge-free pixels within 2, pixels off by more than 8 at most 4% (measured
// 2.6%), mean difference at most 1.5 (measured 0.88).
TEST(VkAgainstGl, TheSameFrameOnBothBackends) {
    auto gl = create_gl_headless();
    if (!gl.ok()) GTEST_SKIP() << "no OpenGL to compare with: " << gl.error().message;
    auto vk = create_vulkan_headless();
    ASSERT_TRUE(vk.ok()) << vk.error().message;
    const model::Model model = load_aircraft();
    auto gl_frames = FramePainter::create(**gl, model);
    auto vk_frames = FramePainter::create(**vk, model);
    ASSERT_TRUE(gl_frames.ok() && vk_frames.ok());
    FrameSpec s =
        make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");  // labels and overlays on, 4 samples
    ASSERT_EQ(s.samples, 4);
    auto a = gl_frames->render(s);
    auto b = vk_frames->render(s);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->rgba.size(), b->rgba.size());

    const auto flat = [](const Image& im, int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int xx = std::clamp(x + dx, 0, im.width - 1),
                          yy = std::clamp(y + dy, 0, im.height - 1);
                for (int c = 0; c < 4; ++c)
                    if (std::abs(int(im.pixel(xx, yy)[c]) - int(im.pixel(x, y)[c])) > 2)
                        return false;
            }
        return true;
    };
    int worst = 0, over8 = 0, flat_worst = 0;
    double sum = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            int d = 0;
            for (int c = 0; c < 4; ++c)
                d = std::max(d, std::abs(int(a->pixel(x, y)[c]) - int(b->pixel(x, y)[c])));
            worst = std::max(worst, d);
            over8 += d > 8;
            sum += d;
            if (flat(*a, x, y) && flat(*b, x, y)) flat_worst = std::max(flat_worst, d);
        }
    const double pixels = double(s.width) * s.height;
    std::cout << "GL vs Vulkan, 320x180 gimbal lock, 4 samples: max channel difference " << worst
              << ", pixels differing by more than 8: " << over8 << " (" << 100 * over8 / pixels
              << "%), mean " << sum / pixels << ", away from edges at most " << flat_worst << "\n";
    EXPECT_LE(flat_worst, 2);
    EXPECT_LE(over8 / pixels, 0.04);
    EXPECT_LE(sum / pixels, 1.5);

    // One sample, no lines (labels, ghosts, the model): the same bytes.
    s.samples = 1;
    s.overlays = [] {
        Scenario::Overlays o;  // labels and ghosts only
        o.world_axes = o.ground_grid = o.local_axes = o.nose_path = o.rotation_axis = false;
        return o;
    }();
    auto a1 = gl_frames->render(s);
    auto b1 = vk_frames->render(s);
    ASSERT_TRUE(a1.ok() && b1.ok());
    EXPECT_EQ(differing(*a1, *b1), 0) << "max difference " << max_difference(*a1, *b1);
}

}  // namespace
}  // namespace attitude::render
