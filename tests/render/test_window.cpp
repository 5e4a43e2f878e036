// A device in a GLFW window, one source for both backends: compiled twice,
// with ATTITUDE_TEST_ON_VULKAN 0 into attitude_gl_window_tests
// (create_gl_window; ctest test gl_window, labels "gl;viewer", suite
// GlWindow) and 1 into attitude_vk_window_tests (create_vulkan_window, the
// validation layer on; test vk_window, labels "vulkan;viewer", suite
// VkWindow). Run under Xvfb by ctest: the captured frame is the headless
// frame, byte for byte, before and after a resize (on Vulkan the swapchain
// re-made at the new size); the X screen shows it (the copy or blit into the
// window and the swap or present happened, not only the offscreen drawing); a
// frame of another size is scaled into the window; the panels show; and
// without a display, or with a window made for the other API, the error says
// so. On Vulkan, whatever the layer reports while a device is destroyed (a
// swapchain or surface left alive) is printed as "Vulkan validation at
// shutdown", which fails the ctest test (FAIL_REGULAR_EXPRESSION in
// CMakeLists.txt).
//
// Map: the backend (devices, names, validation checks) | helpers | the tests
// both backends run | Vulkan only: an unknown device name.
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/orientation_spec.hpp"
#include "frame_painter.hpp"
#include "model/gltf_loader.hpp"
#include "read_frame.hpp"
#include "render/window.hpp"

#ifndef ATTITUDE_TEST_ON_VULKAN
#error "ATTITUDE_TEST_ON_VULKAN must be 0 (OpenGL) or 1 (Vulkan): see tests/render/CMakeLists.txt"
#endif

namespace attitude::render {
namespace {

// ---- The backend ----------------------------------------------------------
#if ATTITUDE_TEST_ON_VULKAN
#define WINDOW_SUITE VkWindow
constexpr Backend kApi = Backend::Vulkan;
// Compiled twice for Vulkan: vk (the swapchain) and vk_shm (X11 shared
// memory, render/x11_shm_present.hpp). The ctest test is NAME_window; it
// grabs NAME_window_*.png.
constexpr const char* kName = ATTITUDE_TEST_NAME;
constexpr const char* kTitle = "attitude vulkan window test";
constexpr bool kSharedMemory = ATTITUDE_TEST_VK_SHARED_MEMORY;
constexpr const char* kShown =
    kSharedMemory ? ", shown through X11 shared memory" : ", shown by a swapchain";

VulkanOptions validating() {
    VulkanOptions o;
    o.validation = true;
    o.present =
        kSharedMemory ? VulkanOptions::Present::SharedMemory : VulkanOptions::Present::Swapchain;
    return o;
}

// Every message the layer has for the device, as test failures.
void expect_no_validation_messages(const Device& device, const char* when) {
    for (const auto& m : vulkan_validation_messages(device))
        ADD_FAILURE() << when << ": " << m;
}

// Headless frames come from the same lavapipe, so the same bytes.
Result<std::unique_ptr<Device>> create_headless() {
    return create_vulkan_headless(validating());
}

// lavapipe by name: the headless frames are lavapipe's, and a GPU would be
// the window's default (see the vsync device below).
Result<std::unique_ptr<Device>> create_window_device(GLFWwindow* window) {
    VulkanOptions on_lavapipe = validating();
    on_lavapipe.device_name = "llvmpipe";
    return create_vulkan_window(window, on_lavapipe, false);
}
void expect_window_device_info(const Device& device) {
    EXPECT_EQ(device.info().api, "Vulkan");
    EXPECT_EQ(device.info().context,
              std::string("GLFW window, device 'llvmpipe' as asked, validation on") + kShown);
    EXPECT_NE(device.info().renderer.find("llvmpipe"), std::string::npos) << device.info().renderer;
}

// A vsync (FIFO) device with no name: the first device that presents to the
// window, and info says so.
Result<std::unique_ptr<Device>> create_vsync_window_device(GLFWwindow* window) {
    return create_vulkan_window(window, validating(), true);
}
void expect_vsync_device_info(const Device& device) {
    EXPECT_EQ(
        device.info().context,
        std::string("GLFW window, the first device that presents to it, validation on") + kShown);
    std::cout << "window device by default: " << device.info().renderer << "\n";
}

// Without a window, or with a window that has an OpenGL context.
constexpr Backend kOtherApi = Backend::Gl;
Result<std::unique_ptr<Device>> create_window_device_for_any(GLFWwindow* window) {
    return create_vulkan_window(window);
}
constexpr const char* kRefusalOfTheOtherApi = "OpenGL";
#else
#define WINDOW_SUITE GlWindow
constexpr Backend kApi = Backend::Gl;
constexpr const char* kName =
    ATTITUDE_TEST_NAME;  // "gl": the ctest test is gl_window; grabs gl_window_*.png
constexpr const char* kTitle = "attitude gl window test";

// OpenGL has no validation layer.
void expect_no_validation_messages(const Device&, const char*) {}

// Made before any window exists: one GL context current per thread at a
// time (EGL and GLX cannot both be).
Result<std::unique_ptr<Device>> create_headless() {
    return create_gl_headless();
}

Result<std::unique_ptr<Device>> create_window_device(GLFWwindow* window) {
    return create_gl_window(window, false);
}
void expect_window_device_info(const Device& device) {
    EXPECT_EQ(device.info().context, "GLFW window");
    EXPECT_NE(device.info().version.find("4.5"), std::string::npos) << device.info().version;
}

Result<std::unique_ptr<Device>> create_vsync_window_device(GLFWwindow* window) {
    return create_gl_window(window, true);
}
void expect_vsync_device_info(const Device&) {}

// A window opened for Vulkan has no GL context.
constexpr Backend kOtherApi = Backend::Vulkan;
Result<std::unique_ptr<Device>> create_window_device_for_any(GLFWwindow* window) {
    return create_gl_window(window);
}
constexpr const char* kRefusalOfTheOtherApi = "no OpenGL context";
#endif

// ---- Helpers ----------------------------------------------------------------

// The small frame has a background of its own, so that a window showing
// only part of it (the rest left from the frame before) cannot pass for it.
FrameSpec aircraft_frame(int width, int height) {
    FrameSpec s;
    if (width == 320) s.background = {0.8f, 0.35f, 0.2f, 1.0f};
    s.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    s.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    s.methods.assign(kFiveMethods.begin(), kFiveMethods.end());
    s.width = width;
    s.height = height;
    return s;
}

model::Model load_aircraft() {
    model::LoadOptions o;
    o.placement = ModelPlacement::Fit;
    auto m = model::load_gltf(ATTITUDE_AIRCRAFT, o);
    EXPECT_TRUE(m.ok()) << m.error().message;
    return m.ok() ? std::move(m).value() : model::Model{};
}

// Headless frames of the same specs, on the same driver as the window's.
std::vector<Image> headless_frames(const model::Model& model,
                                   const std::vector<std::pair<int, int>>& sizes) {
    std::vector<Image> images;
    auto device = create_headless();
    EXPECT_TRUE(device.ok()) << device.error().message;
    if (!device) return images;
    auto frames = FramePainter::create(**device, model);
    EXPECT_TRUE(frames.ok()) << frames.error().message;
    if (!frames) return images;
    for (auto [w, h] : sizes) {
        auto image = frames->render(aircraft_frame(w, h));
        EXPECT_TRUE(image.ok()) << image.error().message;
        images.push_back(image.ok() ? std::move(image).value() : Image{});
    }
    expect_no_validation_messages(**device, "headless");
    return images;
}

// The file the grab of `what` is written to: vk_window_grab_resized.png etc.
std::string grab_name(const std::string& what) {
    return std::string(kName) + "_window_grab" + (what.empty() ? "" : "_" + what) + ".png";
}

struct Difference {
    int pixels = 0;   // pixels with any channel different
    int largest = 0;  // the largest channel difference
};
Difference difference(const Image& a, const Image& b) {
    Difference d;
    if (a.width != b.width || a.height != b.height) return {a.width * a.height + 1, 255};
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
        int here = 0;
        for (std::size_t c = 0; c < 4; ++c)
            here = std::max(here, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
        d.largest = std::max(d.largest, here);
        if (here) ++d.pixels;
    }
    return d;
}

// The X screen, grabbed by ImageMagick from the display this test runs on.
Image grab_screen(const std::string& name) {
    const std::string path = std::string(ATTITUDE_TEST_OUTPUT) + "/" + name;
    const std::string command = std::string(ATTITUDE_IMPORT) + " -window root '" + path + "'";
    EXPECT_EQ(std::system(command.c_str()), 0)
        << command << " (DISPLAY=" << (std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") << ")";
    auto image = read_png(path);
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image{};
}

// Mean R, G, B of image's w x h rectangle at (x, y).
std::array<double, 3> mean_rgb(const Image& image, int x, int y, int w, int h) {
    std::array<double, 3> sum{};
    for (int j = y; j < y + h; ++j)
        for (int i = x; i < x + w; ++i)
            for (int c = 0; c < 3; ++c)
                sum[std::size_t(c)] += image.pixel(i, j)[c];
    for (double& s : sum)
        s /= double(w) * double(h);
    return sum;
}

// Pixels of the grab at the window's place that equal the frame's exactly.
int screen_pixels_equal(const Image& grab, int x, int y, const Image& frame) {
    int same = 0;
    for (int j = 0; j < frame.height; ++j)
        for (int i = 0; i < frame.width; ++i)
            if (x + i < grab.width && y + j < grab.height &&
                std::memcmp(grab.pixel(x + i, y + j), frame.pixel(i, j), 3) == 0)
                ++same;
    return same;
}

// Mean absolute channel difference (R, G, B) between the grab at (x, y)
// and a frame.
double mean_abs_difference(const Image& grab, int x, int y, const Image& frame) {
    double sum = 0;
    for (int j = 0; j < frame.height; ++j)
        for (int i = 0; i < frame.width; ++i)
            for (int c = 0; c < 3; ++c)
                sum += std::abs(int(grab.pixel(x + i, y + j)[c]) - int(frame.pixel(i, j)[c]));
    return sum / (3.0 * frame.width * frame.height);
}

// Events until the framebuffer has the size, or two seconds.
bool wait_for_framebuffer_size(const Window& window, int width, int height) {
    for (int i = 0; i < 200; ++i) {
        glfwPollEvents();
        int w = 0, h = 0;
        window.framebuffer_size(w, h);
        if (w == width && h == height) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

// The window's top-left corner on the X screen.
std::pair<int, int> window_position(const Window& window) {
    glfwPollEvents();
    int x = 0, y = 0;
    glfwGetWindowPos(window.handle(), &x, &y);
    return {x, y};
}

class WINDOW_SUITE : public ::testing::Test {
  protected:
    void SetUp() override {
        const char* display = std::getenv("DISPLAY");
        ASSERT_TRUE(display && *display)
            << "run under xvfb-run (ctest does: test " << kName << "_window)";
    }
};

// ---- The tests both backends run ----------------------------------------------

TEST_F(WINDOW_SUITE, ShowsTheHeadlessFrameBeforeAndAfterAResize) {
    const model::Model model = load_aircraft();
    ASSERT_FALSE(model.primitives.empty());
    const std::vector<Image> expected =
        headless_frames(model, {{640, 360}, {800, 500}, {320, 180}});
    ASSERT_EQ(expected.size(), 3u);

    WindowOptions options;
    options.title = kTitle;
    options.width = 640;
    options.height = 360;
    auto window = open_window(kApi, options);
    ASSERT_TRUE(window.ok()) << window.error().message;
    {
        auto device = create_window_device((*window)->handle());
        ASSERT_TRUE(device.ok()) << device.error().message;
        expect_window_device_info(**device);
        auto frames = FramePainter::create(**device, model);
        ASSERT_TRUE(frames.ok()) << frames.error().message;
        ASSERT_TRUE(wait_for_framebuffer_size(**window, 640, 360))
            << "the window did not get 640 x 360 pixels";

        // Pixels are read on demand (read_pixels): an error before any frame
        // has ended and during one; after a frame, that frame, as often as
        // asked, until the next begins.
        auto too_early = (*device)->read_pixels();
        ASSERT_FALSE(too_early.ok());
        EXPECT_NE(too_early.error().message.find("before a frame has ended"), std::string::npos)
            << too_early.error().message;
        auto captured = frames->render(aircraft_frame(640, 360));
        ASSERT_TRUE(captured.ok()) << captured.error().message;
        const Difference d = difference(*captured, expected[0]);
        EXPECT_EQ(d.pixels, 0) << "largest channel difference " << d.largest;
        auto read_again = (*device)->read_pixels();
        ASSERT_TRUE(read_again.ok()) << read_again.error().message;
        EXPECT_EQ(read_again->rgba, captured->rgba);
        ASSERT_TRUE((*device)->begin_frame(640, 360, 4, {0, 0, 0, 1}).ok());
        auto during = (*device)->read_pixels();
        ASSERT_FALSE(during.ok());
        EXPECT_NE(during.error().message.find("during a frame"), std::string::npos)
            << during.error().message;
        ASSERT_TRUE((*device)->end_frame().ok());
        // Shown again for the screen grab below, and read again the same.
        auto next = frames->render(aircraft_frame(640, 360));
        ASSERT_TRUE(next.ok()) << next.error().message;
        EXPECT_EQ(next->rgba, captured->rgba);
        expect_no_validation_messages(**device, "first frames");

        // The screen shows it: the window's area of the X screen, grabbed.
        auto [x, y] = window_position(**window);
        const Image grab = grab_screen(grab_name(""));
        ASSERT_GE(grab.width, x + 640);
        ASSERT_GE(grab.height, y + 360);
        const auto on_screen = mean_rgb(grab, x, y, 640, 360);
        const auto in_frame = mean_rgb(expected[0], 0, 0, 640, 360);
        for (std::size_t c = 0; c < 3; ++c)
            EXPECT_NEAR(on_screen[c], in_frame[c], 1.0) << "channel " << c;
        // The copy (GL) or the blit into the sRGB swapchain image (Vulkan)
        // converts nothing: the screen has the frame's very bytes.
        EXPECT_EQ(screen_pixels_equal(grab, x, y, expected[0]), 640 * 360);

        // Resized: the frame follows the new framebuffer size (on Vulkan the
        // swapchain is re-made). The screen's new strip beyond the old
        // 640 x 360 shows the frame too, so the present was at the new size.
        glfwSetWindowSize((*window)->handle(), 800, 500);
        ASSERT_TRUE(wait_for_framebuffer_size(**window, 800, 500))
            << "the window did not grow to 800 x 500 pixels";
        auto resized = frames->render(aircraft_frame(800, 500));
        ASSERT_TRUE(resized.ok()) << resized.error().message;
        EXPECT_EQ(resized->width, 800);
        EXPECT_EQ(resized->height, 500);
        const Difference dr = difference(*resized, expected[1]);
        EXPECT_EQ(dr.pixels, 0) << "largest channel difference " << dr.largest;
        std::tie(x, y) = window_position(**window);
        const Image grab_resized = grab_screen(grab_name("resized"));
        ASSERT_GE(grab_resized.width, x + 800);
        ASSERT_GE(grab_resized.height, y + 500);
        EXPECT_EQ(screen_pixels_equal(grab_resized, x, y, expected[1]), 800 * 500);
        const auto strip = mean_rgb(grab_resized, x, y + 360, 800, 140);
        const auto strip_frame = mean_rgb(expected[1], 0, 360, 800, 140);
        for (std::size_t c = 0; c < 3; ++c)
            EXPECT_NEAR(strip[c], strip_frame[c], 1.0) << "channel " << c;
        expect_no_validation_messages(**device, "after the resize");

        // A frame smaller than the window is scaled up to fill it (linear
        // filtering): the screen shows it on average, and the capture is the
        // frame itself, at its own size.
        auto small = frames->render(aircraft_frame(320, 180));
        ASSERT_TRUE(small.ok()) << small.error().message;
        EXPECT_EQ(difference(*small, expected[2]).pixels, 0);
        const Image grab_scaled = grab_screen(grab_name("scaled"));
        const auto scaled = mean_rgb(grab_scaled, x, y, 800, 500);
        const auto small_mean = mean_rgb(expected[2], 0, 0, 320, 180);
        for (std::size_t c = 0; c < 3; ++c)
            EXPECT_NEAR(scaled[c], small_mean[c], 3.0) << "channel " << c;
        // The window's corners are the frame's (the background there).
        EXPECT_EQ(std::memcmp(grab_scaled.pixel(x, y), expected[2].pixel(0, 0), 3), 0);
        EXPECT_EQ(std::memcmp(grab_scaled.pixel(x + 799, y + 499), expected[2].pixel(319, 179), 3),
                  0);
        // And it is the small frame scaled, not the 800 x 500 frame left on
        // the screen: nearer (mean absolute difference) to the small frame
        // scaled on the CPU than to the big one.
        Image upscaled{800, 500, std::vector<std::uint8_t>(800 * 500 * 4)};
        for (int j = 0; j < 500; ++j)
            for (int i = 0; i < 800; ++i)
                std::memcpy(upscaled.pixel(i, j), expected[2].pixel(i * 320 / 800, j * 180 / 500),
                            4);
        const double to_small = mean_abs_difference(grab_scaled, x, y, upscaled);
        const double to_big = mean_abs_difference(grab_scaled, x, y, expected[1]);
        std::cout << "scaled frame on screen: mean difference " << to_small
                  << " from the small frame scaled, " << to_big << " from the 800 x 500 frame\n";
        EXPECT_LT(to_small, to_big / 2) << "screen vs the small frame scaled " << to_small
                                        << ", vs the 800 x 500 frame " << to_big;

        // Shrunk below the first size: (re-made again,) still clean.
        glfwSetWindowSize((*window)->handle(), 400, 300);
        ASSERT_TRUE(wait_for_framebuffer_size(**window, 400, 300))
            << "the window did not shrink to 400 x 300 pixels";
        auto shrunk = frames->render(aircraft_frame(400, 300));
        ASSERT_TRUE(shrunk.ok()) << shrunk.error().message;
        EXPECT_EQ(shrunk->width, 400);
        std::tie(x, y) = window_position(**window);
        const Image grab_shrunk = grab_screen(grab_name("shrunk"));
        EXPECT_EQ(screen_pixels_equal(grab_shrunk, x, y, *shrunk), 400 * 300);
        expect_no_validation_messages(**device, "after the second resize");

        // The viewer's panels through the window device: a UiDrawList drawn
        // over a frame shows in the capture, at its place, in its colour.
        {
            UiDrawList ui;
            const std::uint32_t colour = 200u | 30u << 8 | 90u << 16 | 255u << 24;  // #c81e5a
            for (auto [px, py] :
                 {std::pair{100.0f, 50.0f}, {300.0f, 50.0f}, {300.0f, 150.0f}, {100.0f, 150.0f}})
                ui.vertices.push_back({px, py, 0, 0, colour});
            ui.indices = {0, 1, 2, 0, 2, 3};
            ui.commands.push_back(UiCommand{Rect{0, 0, 400, 300}, -1, 0, 6, 0});
            ASSERT_TRUE((*device)->begin_frame(400, 300, 4, {0.05f, 0.05f, 0.05f, 1}).ok());
            (*device)->draw_ui(ui);
            auto with_ui = end_and_read(**device);
            ASSERT_TRUE(with_ui.ok()) << with_ui.error().message;
            ASSERT_EQ(with_ui->width, 400);
            for (auto [px, py] : {std::pair{100, 50}, {200, 100}, {299, 149}}) {
                const std::uint8_t* p = with_ui->pixel(px, py);
                EXPECT_TRUE(std::abs(p[0] - 200) <= 1 && std::abs(p[1] - 30) <= 1 &&
                            std::abs(p[2] - 90) <= 1)
                    << "(" << px << ", " << py << ") is " << int(p[0]) << "," << int(p[1]) << ","
                    << int(p[2]);
            }
            for (auto [px, py] : {std::pair{99, 100}, {300, 100}, {200, 49}, {200, 150}})
                EXPECT_LT(with_ui->pixel(px, py)[0], 100)
                    << "(" << px << ", " << py << ") is not the background";
        }
        expect_no_validation_messages(**device, "the panels");
    }                        // the device goes before its window
    window.value().reset();  // the window goes; the last one terminates GLFW
    // GLFW starts again for the next window, and a vsync device works.
    auto again = open_window(kApi, options);
    ASSERT_TRUE(again.ok()) << again.error().message;
    auto device = create_vsync_window_device((*again)->handle());
    ASSERT_TRUE(device.ok()) << device.error().message;
    expect_vsync_device_info(**device);
    ASSERT_TRUE((*device)->begin_frame(64, 48, 1, {0.2f, 0.4f, 0.6f, 1}).ok());
    auto image = end_and_read(**device);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 64);
    expect_no_validation_messages(**device, "vsync device");
}

// No window, or a window made for the other API (on Vulkan: one with an
// OpenGL context; on OpenGL: one without): the error says so instead of
// drawing or presenting to nothing. The same test on both backends, under
// the names it had before they shared a source.
void refuses_no_window_and_the_other_apis_window() {
    auto none = create_window_device_for_any(nullptr);
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().message.find("no window"), std::string::npos) << none.error().message;
    auto window = open_window(kOtherApi, {"the other api", 64, 64, false});
    if (!window) GTEST_SKIP() << "no window for the other API here: " << window.error().message;
    auto device = create_window_device_for_any((*window)->handle());
    ASSERT_FALSE(device.ok());
    EXPECT_NE(device.error().message.find(kRefusalOfTheOtherApi), std::string::npos)
        << device.error().message;
}
#if ATTITUDE_TEST_ON_VULKAN
TEST_F(WINDOW_SUITE, RefusesNoWindowAndAnOpenGLWindow) {
    refuses_no_window_and_the_other_apis_window();
}
#else
TEST_F(WINDOW_SUITE, RefusesAWindowWithoutAnOpenGLContext) {
    refuses_no_window_and_the_other_apis_window();
}
#endif

// No display: open_window fails with a message that says what to do, and
// GLFW can start again once there is one.
TEST_F(WINDOW_SUITE, NoDisplayIsAClearError) {
    const std::string display = std::getenv("DISPLAY");
    unsetenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    const std::string saved_wayland = wayland ? wayland : "";
    unsetenv("WAYLAND_DISPLAY");
    auto window = open_window(kApi, {"no display", 64, 64, false});
    setenv("DISPLAY", display.c_str(), 1);
    if (!saved_wayland.empty()) setenv("WAYLAND_DISPLAY", saved_wayland.c_str(), 1);
    ASSERT_FALSE(window.ok());
    const std::string& m = window.error().message;
    EXPECT_EQ(m.rfind("cannot open a window", 0), 0u) << m;
    EXPECT_NE(m.find("DISPLAY is not set"), std::string::npos) << m;
    EXPECT_NE(m.find("attitude shot"), std::string::npos) << m;
    auto later = open_window(kApi, {"display again", 64, 64, false});
    EXPECT_TRUE(later.ok()) << later.error().message;
}

#if ATTITUDE_TEST_ON_VULKAN
// ---- Vulkan only --------------------------------------------------------------

// The device chosen by name must be one that exists; the message lists them.
TEST_F(WINDOW_SUITE, AnUnknownDeviceNameListsTheDevices) {
    auto window = open_window(Backend::Vulkan, {"unknown device", 64, 64, false});
    ASSERT_TRUE(window.ok()) << window.error().message;
    VulkanOptions options;
    options.device_name = "no-such-gpu";
    auto device = create_vulkan_window((*window)->handle(), options);
    ASSERT_FALSE(device.ok());
    EXPECT_NE(device.error().message.find("no-such-gpu"), std::string::npos)
        << device.error().message;
    EXPECT_NE(device.error().message.find("llvmpipe"), std::string::npos) << device.error().message;
}
#endif  // Vulkan only

}  // namespace
}  // namespace attitude::render
