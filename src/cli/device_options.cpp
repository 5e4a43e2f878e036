#include "cli/device_options.hpp"

#include <algorithm>

#include "cli/commands.hpp"

namespace attitude::cli {

void add_device_options(CLI::App* sub, DeviceArgs& a, const DeviceOptionSet& which) {
    // The registered backends (render/backend.hpp), as parse_device_args takes them.
    sub->add_option("--backend", a.backend,
                    render::backend_id_list(which.all_backends ? "all" : ""))
        ->capture_default_str();
    if (which.gl_context)
        sub->add_option("--gl-context", a.gl_context, kGlContextHelp)->capture_default_str();
    if (which.vk_device)
        sub->add_option("--vk-device", a.vk_device,
                        "Vulkan device, any part of its name, e.g. llvmpipe (default: lavapipe, "
                        "the CPU device, "
                        "else the first)");
    if (which.validation)
        sub->add_flag("--validation", a.validation,
                      "Vulkan: run under VK_LAYER_KHRONOS_validation; any message it reports fails "
                      "the run (exit "
                      "1)");
}

Result<render::GlContextKind> parse_gl_context(const std::string& value) {
    if (value == "auto") return render::GlContextKind::Auto;
    if (value == "egl") return render::GlContextKind::Egl;
    if (value == "egl-device") return render::GlContextKind::EglDevice;
    if (value == "osmesa") return render::GlContextKind::OsMesa;
    return error("--gl-context '" + value + "': expected auto, egl, egl-device or osmesa");
}

Result<DeviceChoice> parse_device_args(const DeviceArgs& a, const DeviceOptionSet& which) {
    DeviceChoice c;
    if (which.all_backends && a.backend == "all") {
        c.backends = render::registered_backends();
    } else if (const auto b = render::parse_backend(a.backend)) {
        c.backends = {*b};
    } else {
        return error("--backend '" + a.backend + "': expected " +
                     render::backend_id_list(which.all_backends ? "all" : ""));
    }
    // The Vulkan backend's own options: wherever Vulkan is among the backends chosen.
    const bool vulkan = std::ranges::find(c.backends, render::Backend::Vulkan) != c.backends.end();
    if (!vulkan && !a.vk_device.empty()) return error("--vk-device: only with --backend vulkan");
    if (!vulkan && a.validation) return error("--validation: only with --backend vulkan");
    const auto context = parse_gl_context(a.gl_context);
    if (!context) return context.error();
    c.headless.gl_context = *context;
    c.headless.vulkan.device_name = a.vk_device;
    c.headless.vulkan.validation = a.validation;
    return c;
}

}  // namespace attitude::cli
