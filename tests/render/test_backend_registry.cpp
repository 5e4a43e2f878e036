// The table of backends (render/backend.hpp), on the CPU (ctest label cpu):
// a third backend, "fake", registered at run time with recording devices
// (render/recording_device.hpp) as its headless and window devices, is
// offered wherever a backend is chosen: --backend, its help and its error,
// "all", create_headless and create_window_device, golden's device, file
// names and reports, the viewer's ImGui start. Each test fails if that
// place kept a list of its own (gl and vulkan) instead of asking the table.
#include <gtest/gtest.h>
#include <imgui_impl_glfw.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/device_options.hpp"
#include "golden/golden.hpp"
#include "render/backend.hpp"
#include "render/recording_device.hpp"
#include "viewer/ui_platform.hpp"

namespace attitude::render {

// GoogleTest prints a backend with this (found by argument-dependent lookup,
// so outside the unnamed namespace).
void PrintTo(Backend backend, std::ostream* os) {
    *os << backend_id(backend);
}

namespace {

// What the fake's factories were given, so that a test can tell that its
// options reached them.
struct FakeCalls {
    int headless = 0;
    GlContextKind gl_context = GlContextKind::Auto;
    int window_devices = 0;
    GLFWwindow* window = nullptr;
    bool vsync = true;
};
FakeCalls g_fake_calls;

// Registered once per process, by the first test that asks (ctest runs
// each test in a process of its own; the whole executable shares one).
Backend fake() {
    static const Backend backend = [] {
        BackendInfo b;
        b.id = "fake";
        b.name = "Fake API";
        b.create_headless = [](const HeadlessOptions& o) -> Result<std::unique_ptr<Device>> {
            ++g_fake_calls.headless;
            g_fake_calls.gl_context = o.gl_context;
            return std::unique_ptr<Device>(std::make_unique<RecordingDevice>());
        };
        b.window_hints = []() -> Result<bool> { return true; };
        b.window_advice = "try --backend gl";
        b.create_window_device =
            [](GLFWwindow* window,
               const WindowDeviceOptions& o) -> Result<std::unique_ptr<Device>> {
            ++g_fake_calls.window_devices;
            g_fake_calls.window = window;
            g_fake_calls.vsync = o.vsync;
            return std::unique_ptr<Device>(std::make_unique<RecordingDevice>());
        };
        b.window_api = WindowApi::Other;
        return register_backend(std::move(b));
    }();
    return backend;
}

TEST(FakeBackend, ParsesByItsIdAndKeepsItsNames) {
    const Backend b = fake();
    ASSERT_TRUE(parse_backend("fake").has_value());
    EXPECT_EQ(*parse_backend("fake"), b);
    EXPECT_EQ(backend_id(b), "fake");
    EXPECT_EQ(backend_name(b), "Fake API");
    // The built-in ones keep theirs.
    EXPECT_EQ(parse_backend("gl"), Backend::Gl);
    EXPECT_EQ(parse_backend("vulkan"), Backend::Vulkan);
    EXPECT_EQ(backend_name(Backend::Gl), "OpenGL 4.5 core");
    EXPECT_EQ(backend_name(Backend::Vulkan), "Vulkan");
}

TEST(FakeBackend, IsRegisteredAfterTheBuiltInOnes) {
    const std::vector<Backend> expected{Backend::Gl, Backend::Vulkan, fake()};
    EXPECT_EQ(registered_backends(), expected);
    EXPECT_EQ(backend_id_list(), "gl, vulkan or fake");
    EXPECT_EQ(backend_id_list("all"), "gl, vulkan, fake or all");
}

TEST(FakeBackend, CreateHeadlessMakesItsDeviceWithTheOptionsGiven) {
    g_fake_calls = {};
    HeadlessOptions options;
    options.gl_context = GlContextKind::OsMesa;
    auto device = create_headless(fake(), options);
    ASSERT_TRUE(device.ok()) << device.error().message;
    EXPECT_NE(dynamic_cast<RecordingDevice*>(device->get()), nullptr);
    EXPECT_EQ(g_fake_calls.headless, 1);
    EXPECT_EQ(g_fake_calls.gl_context, GlContextKind::OsMesa);
}

TEST(FakeBackend, CreateWindowDeviceMakesItsWindowDevice) {
    g_fake_calls = {};
    int not_a_window = 0;  // never dereferenced: the fake only keeps the pointer
    auto* window = reinterpret_cast<GLFWwindow*>(&not_a_window);
    WindowDeviceOptions options;
    options.vsync = false;
    auto device = create_window_device(fake(), window, options);
    ASSERT_TRUE(device.ok()) << device.error().message;
    EXPECT_NE(dynamic_cast<RecordingDevice*>(device->get()), nullptr);
    EXPECT_EQ(g_fake_calls.window_devices, 1);
    EXPECT_EQ(g_fake_calls.window, window);
    EXPECT_FALSE(g_fake_calls.vsync);
}

// ---- the command line's --backend (cli/device_options.cpp) ----

cli::DeviceArgs backend_args(const std::string& backend) {
    cli::DeviceArgs a;
    a.backend = backend;
    return a;
}

TEST(FakeBackend, BackendOptionAcceptsIt) {
    const Backend b = fake();
    const auto chosen = cli::parse_device_args(backend_args("fake"), cli::kShotDevices);
    ASSERT_TRUE(chosen.ok()) << chosen.error().message;
    EXPECT_EQ(chosen->backends, std::vector<Backend>{b});
}

TEST(FakeBackend, BackendAllIncludesIt) {
    const Backend b = fake();
    const auto chosen = cli::parse_device_args(backend_args("all"), cli::kGoldenDevices);
    ASSERT_TRUE(chosen.ok()) << chosen.error().message;
    EXPECT_EQ(chosen->backends, (std::vector<Backend>{Backend::Gl, Backend::Vulkan, b}));
}

TEST(FakeBackend, BackendOptionErrorListsIt) {
    fake();
    const auto one = cli::parse_device_args(backend_args("metal"), cli::kShotDevices);
    ASSERT_FALSE(one.ok());
    EXPECT_EQ(one.error().message, "--backend 'metal': expected gl, vulkan or fake");
    const auto any = cli::parse_device_args(backend_args("metal"), cli::kGoldenDevices);
    ASSERT_FALSE(any.ok());
    EXPECT_EQ(any.error().message, "--backend 'metal': expected gl, vulkan, fake or all");
}

TEST(FakeBackend, BackendOptionHelpListsIt) {
    fake();
    CLI::App app;
    cli::DeviceArgs shot, golden;
    CLI::App* shot_command = app.add_subcommand("shot");
    CLI::App* golden_command = app.add_subcommand("golden");
    cli::add_device_options(shot_command, shot, cli::kShotDevices);
    cli::add_device_options(golden_command, golden, cli::kGoldenDevices);
    EXPECT_EQ(shot_command->get_option("--backend")->get_description(), "gl, vulkan or fake");
    EXPECT_EQ(golden_command->get_option("--backend")->get_description(),
              "gl, vulkan, fake or all");
}

// The Vulkan backend's options stay Vulkan's: a new backend is not taken
// for Vulkan.
TEST(FakeBackend, VulkanOptionsAreRefusedWithIt) {
    fake();
    cli::DeviceArgs a = backend_args("fake");
    a.vk_device = "llvmpipe";
    const auto chosen = cli::parse_device_args(a, cli::kShotDevices);
    ASSERT_FALSE(chosen.ok());
    EXPECT_EQ(chosen.error().message, "--vk-device: only with --backend vulkan");
}

// ---- golden (golden/golden.cpp) ----

TEST(FakeBackend, GoldenRunsOnItsDevice) {
    g_fake_calls = {};
    golden::RunOptions options;
    options.gl_context = GlContextKind::EglDevice;
    std::ostringstream progress;
    const golden::BackendReport report = golden::run_backend(fake(), {}, options, progress);
    EXPECT_EQ(report.backend, fake());
    EXPECT_TRUE(report.device_ok) << report.device_error;
    EXPECT_EQ(report.device.renderer, "recording device");
    EXPECT_EQ(g_fake_calls.gl_context, GlContextKind::EglDevice);
}

TEST(FakeBackend, GoldenFilesAreNamedByItsId) {
    EXPECT_EQ(golden::golden_file_name("flip", 3, 9, fake()), "flip-0003.fake.png");
    EXPECT_EQ(golden::driver_file_name("flip", fake()), "flip.fake.driver.json");
}

// A golden of the fake's whose scenario is gone is an orphan; one whose
// scenario is there is not.
TEST(FakeBackend, GoldenFindsItsOrphans) {
    fake();
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("attitude-backend-registry-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const char* file : {"kept.fake.png", "lost.fake.png", "lost.fake.driver.json"})
        std::ofstream(dir / file) << "x";
    golden::Case kept;
    kept.name = "kept";
    const std::vector<std::string> orphans = golden::orphaned_goldens(dir.string(), {kept});
    fs::remove_all(dir);
    EXPECT_EQ(orphans, (std::vector<std::string>{(dir / "lost.fake.driver.json").string(),
                                                 (dir / "lost.fake.png").string()}));
}

TEST(FakeBackend, GoldenReportsOfItReadBack) {
    golden::BackendReport report;
    report.backend = fake();
    report.device_ok = true;
    golden::ImageResult image;
    image.name = "flip";
    image.backend = fake();
    report.images.push_back(image);
    const auto back = golden::backend_report_from_json(golden::to_json(report));
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->backend, fake());
    ASSERT_EQ(back->images.size(), 1u);
    EXPECT_EQ(back->images[0].backend, fake());
}

TEST(FakeBackend, GoldenReportOfAnUnknownBackendListsIt) {
    golden::BackendReport report;
    report.backend = fake();
    std::string text = golden::to_json(report);
    const std::string id = "\"fake\"";
    text.replace(text.find(id), id.size(), "\"metal\"");
    const auto back = golden::backend_report_from_json(text);
    ASSERT_FALSE(back.ok());
    EXPECT_EQ(back.error().message,
              "a golden backend report names no backend (gl, vulkan or fake)");
}

// ---- the viewer's panels (viewer/ui_platform.cpp) ----

// ImGui's GLFW backend is started as the registry says the window is: the
// fake's as "other", never as Vulkan's.
TEST(FakeBackend, ViewerStartsImGuiForItsWindowApi) {
    EXPECT_EQ(viewer::imgui_glfw_init(fake()), &ImGui_ImplGlfw_InitForOther);
    EXPECT_EQ(viewer::imgui_glfw_init(Backend::Gl), &ImGui_ImplGlfw_InitForOpenGL);
    EXPECT_EQ(viewer::imgui_glfw_init(Backend::Vulkan), &ImGui_ImplGlfw_InitForVulkan);
}

}  // namespace
}  // namespace attitude::render
