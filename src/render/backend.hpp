// The graphics APIs a device draws with, registered once: for each its id
// ("gl", "vulkan": as --backend, golden's file names and reports spell it),
// its name for people, its headless device, and its window (the GLFW hints,
// the advice when none opens, the device that draws into it, and what ImGui's
// GLFW backend is told the window is). Whatever chooses by backend asks this
// table: --backend, its help and its "all" (cli/device_options.cpp), golden's
// devices, file names and reports, the viewer's window and panels. So a
// backend is added in one place, render/backend.cpp, and a test registers
// one more at run time (tests/render/test_backend_registry.cpp).
//
// Declared here, with the device interface and no GPU header; defined with
// the table in render/backend.cpp, which the backends' library builds (the
// built-in entries call their factories and GLFW).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "render/device.hpp"

struct GLFWwindow;  // the viewer's window (render/window.hpp); no GLFW header here

namespace attitude::render {

// A registered backend: its place in the table. Not an enum, so that no
// switch can list the built-in backends and silently miss a registered one.
class Backend {
  public:
    static const Backend Gl, Vulkan;  // the built-in ones, first in the table
    constexpr std::size_t index() const { return index_; }
    friend constexpr auto operator<=>(Backend, Backend) = default;

  private:
    constexpr explicit Backend(std::size_t index) : index_(index) {}
    // The one way to a Backend besides the two above: a registered id.
    friend std::optional<Backend> parse_backend(std::string_view id);
    std::size_t index_;
};
inline constexpr Backend Backend::Gl{0};
inline constexpr Backend Backend::Vulkan{1};

// What ImGui's GLFW platform backend is told a window is
// (ImGui_ImplGlfw_InitForOpenGL, ...ForVulkan, ...ForOther): the one part of
// the viewer's panels that depends on the backend. The panels are drawn by
// the device itself (Device::draw_ui), and ImGui's new-frame and shutdown
// are the same for every window, so this is all the viewer needs to know,
// and the viewer turns it into ImGui's call (viewer/ui_platform.cpp): a
// table keyed by backend in the viewer would be a second place to add a
// backend, and render/ may not include ImGui (docs/style.md, modules).
enum class WindowApi { OpenGl, Vulkan, Other };

// A window device's settings (render/window.hpp opens the window).
struct WindowDeviceOptions {
    VulkanOptions vulkan;  // the Vulkan backend's: its device, validation, presentation
    bool vsync = true;     // wait for the display
};

struct BackendInfo {
    std::string id;    // "gl": as --backend takes it; never "all" (--backend all is every backend)
    std::string name;  // "OpenGL 4.5 core": what messages call it
    std::function<Result<std::unique_ptr<Device>>(const HeadlessOptions&)> create_headless;
    // The window, or none (empty functions): a backend that draws headless
    // only. window_hints runs after GLFW has started and set its default
    // hints, and sets the backend's own (the client API, a context version),
    // or says why GLFW can open no window for it.
    std::function<Result<bool>()> window_hints;
    std::string window_advice;  // what to try when GLFW opens no window: "try --backend gl"
    std::function<Result<std::unique_ptr<Device>>(GLFWwindow*, const WindowDeviceOptions&)>
        create_window_device;
    WindowApi window_api = WindowApi::Other;
};

// Adds a backend after the others and returns it. The id must be new, and
// create_headless set (programmer errors: asserted). Not thread-safe: a
// backend is registered before anything that may run on other threads.
Backend register_backend(BackendInfo info);

// Every registered backend, in the order registered: gl, vulkan, then any
// other (what --backend all runs, and golden's reports are ordered by).
std::vector<Backend> registered_backends();
const BackendInfo& backend_info(Backend backend);
std::string_view backend_id(Backend backend);
std::string_view backend_name(Backend backend);
std::optional<Backend> parse_backend(std::string_view id);
// The registered ids for a message or a help text, the last after "or":
// "gl or vulkan"; with `also` (a further choice) "gl, vulkan or all".
std::string backend_id_list(std::string_view also = {});

// The backend's headless device, as the command line's device options
// choose it.
Result<std::unique_ptr<Device>> create_headless(Backend backend,
                                                const HeadlessOptions& options = {});
// The backend's device in `window`, which open_window(backend) opened; an
// error for a backend that draws headless only.
Result<std::unique_ptr<Device>> create_window_device(Backend backend, GLFWwindow* window,
                                                     const WindowDeviceOptions& options = {});

}  // namespace attitude::render
