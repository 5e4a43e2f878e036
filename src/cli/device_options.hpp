// The device options of shot, view and golden, declared and checked in one
// place: --backend, --gl-context, --vk-device, --validation, each where its
// subcommand has it, with the same words and the same refusals.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/backend.hpp"
#include "render/device.hpp"

namespace attitude::cli {

struct DeviceArgs {
    std::string backend = "gl";       // a backend's id (render/backend.hpp), or "all" where allowed
    std::string gl_context = "auto";  // --gl-context
    std::string vk_device;            // --vk-device: a substring of the Vulkan device's name
    bool validation = false;  // --validation: VK_LAYER_KHRONOS_validation, any message fails
};

// Which options a subcommand offers.
struct DeviceOptionSet {
    bool all_backends = false;  // --backend may be "all" (golden)
    bool gl_context = true;     // headless OpenGL only: the viewer's window makes its own
    bool vk_device = true;
    bool validation = true;
};

// Shot has them all; the viewer's window makes its own GL context and has no
// validation switch; golden runs all backends by default and picks devices
// itself.
inline constexpr DeviceOptionSet kShotDevices{};
inline constexpr DeviceOptionSet kViewDevices{false, false, true, false};
inline constexpr DeviceOptionSet kGoldenDevices{true, true, false, false};

void add_device_options(CLI::App* sub, DeviceArgs& args, const DeviceOptionSet& which);

// What the options chose: the backends in order (one, or every registered
// backend for "all": gl, vulkan, then any other) and each backend's settings.
// Errors are the messages for exit status 2, naming the option as typed.
struct DeviceChoice {
    std::vector<render::Backend> backends;
    render::HeadlessOptions headless;
};
Result<DeviceChoice> parse_device_args(const DeviceArgs& args, const DeviceOptionSet& which);

}  // namespace attitude::cli
