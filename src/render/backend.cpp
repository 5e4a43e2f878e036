// The table of backends (render/backend.hpp): OpenGL and Vulkan, the one
// place a backend is added, and the lookups everything else goes through.
#include "render/backend.hpp"

#include <GLFW/glfw3.h>

#include <cassert>
#include <deque>

namespace attitude::render {

namespace {

BackendInfo gl_backend() {
    BackendInfo b;
    b.id = "gl";
    b.name = "OpenGL 4.5 core";
    b.create_headless = [](const HeadlessOptions& o) { return create_gl_headless(o.gl_context); };
    b.window_hints = []() -> Result<bool> {
        glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        // The device draws into its own sRGB targets and copies the encoded
        // bytes to the window, so the window's framebuffer needs no depth,
        // no samples and no sRGB conversion.
        glfwWindowHint(GLFW_DEPTH_BITS, 0);
        glfwWindowHint(GLFW_STENCIL_BITS, 0);
        glfwWindowHint(GLFW_SAMPLES, 0);
        return true;
    };
    b.window_advice = "try --backend vulkan, or check the driver with glxinfo";
    b.create_window_device = [](GLFWwindow* window, const WindowDeviceOptions& o) {
        return create_gl_window(window, o.vsync);
    };
    b.window_api = WindowApi::OpenGl;
    return b;
}

BackendInfo vulkan_backend() {
    BackendInfo b;
    b.id = "vulkan";
    b.name = "Vulkan";
    b.create_headless = [](const HeadlessOptions& o) { return create_vulkan_headless(o.vulkan); };
    b.window_hints = []() -> Result<bool> {
        if (!glfwVulkanSupported())
            return error(
                "cannot open a Vulkan window: GLFW found no Vulkan loader with surface support "
                "(install libvulkan1 and mesa-vulkan-drivers, or try --backend gl)");
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        return true;
    };
    b.window_advice = "try --backend gl";
    b.create_window_device = [](GLFWwindow* window, const WindowDeviceOptions& o) {
        return create_vulkan_window(window, o.vulkan, o.vsync);
    };
    b.window_api = WindowApi::Vulkan;
    return b;
}

// A deque: registering one more keeps the references backend_info gave out.
// Made on first use, so that no static initialisation order is involved.
std::deque<BackendInfo>& table() {
    static std::deque<BackendInfo> backends = [] {
        std::deque<BackendInfo> t{gl_backend(), vulkan_backend()};
        assert(t[Backend::Gl.index()].id == "gl" && t[Backend::Vulkan.index()].id == "vulkan");
        return t;
    }();
    return backends;
}

}  // namespace

Backend register_backend(BackendInfo info) {
    assert(!info.id.empty() && info.id != "all" && !parse_backend(info.id) && info.create_headless);
    const std::string id = info.id;
    table().push_back(std::move(info));
    return *parse_backend(id);
}

std::vector<Backend> registered_backends() {
    std::vector<Backend> all;
    for (const BackendInfo& b : table())
        all.push_back(*parse_backend(b.id));
    return all;
}

const BackendInfo& backend_info(Backend backend) {
    assert(backend.index() < table().size());
    return table()[backend.index()];
}

std::string_view backend_id(Backend backend) {
    return backend_info(backend).id;
}
std::string_view backend_name(Backend backend) {
    return backend_info(backend).name;
}

std::optional<Backend> parse_backend(std::string_view id) {
    for (std::size_t i = 0; i < table().size(); ++i)
        if (table()[i].id == id) return Backend(i);
    return std::nullopt;
}

std::string backend_id_list(std::string_view also) {
    std::vector<std::string_view> words;
    for (const BackendInfo& b : table())
        words.push_back(b.id);
    if (!also.empty()) words.push_back(also);
    std::string list;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i > 0) list += i + 1 == words.size() ? " or " : ", ";
        list += words[i];
    }
    return list;
}

Result<std::unique_ptr<Device>> create_headless(Backend backend, const HeadlessOptions& options) {
    return backend_info(backend).create_headless(options);
}

Result<std::unique_ptr<Device>> create_window_device(Backend backend, GLFWwindow* window,
                                                     const WindowDeviceOptions& options) {
    const BackendInfo& b = backend_info(backend);
    if (!b.create_window_device)
        return error(b.name + ": no window device (it draws headless only)");
    return b.create_window_device(window, options);
}

}  // namespace attitude::render
