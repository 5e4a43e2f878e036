// GLFW windows for the viewer (render/window.hpp).
#include "render/window.hpp"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace attitude::render {

namespace {

int g_open_windows = 0;
std::string g_last_glfw_error;

void remember_glfw_error(int, const char* description) { g_last_glfw_error = description ? description : "?"; }

}  // namespace

Window::~Window() {
    glfwDestroyWindow(window_);
    if (--g_open_windows == 0) glfwTerminate();
}

void Window::framebuffer_size(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }
void Window::window_size(int& width, int& height) const { glfwGetWindowSize(window_, &width, &height); }
bool Window::should_close() const { return glfwWindowShouldClose(window_) != 0; }

Result<std::unique_ptr<Window>> open_window(Backend api, const WindowOptions& options) {
    glfwSetErrorCallback(&remember_glfw_error);
    if (g_open_windows == 0) {
        g_last_glfw_error.clear();
        if (!glfwInit()) {
            const char* display = std::getenv("DISPLAY");
            const char* wayland = std::getenv("WAYLAND_DISPLAY");
            std::string m = "cannot open a window: GLFW could not start (" + g_last_glfw_error + ")";
            if ((!display || !*display) && (!wayland || !*wayland))
                m += "; no display: DISPLAY is not set (run under a desktop, or xvfb-run; "
                     "'attitude shot' renders without one)";
            return error(m);
        }
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);  // high DPI: the window grows with the monitor's scale
    if (api == Backend::Gl) {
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
    } else {
        if (g_open_windows == 0 && !glfwVulkanSupported()) {
            glfwTerminate();
            return error("cannot open a Vulkan window: GLFW found no Vulkan loader with surface support "
                         "(install libvulkan1 and mesa-vulkan-drivers, or try --backend gl)");
        }
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    }
    g_last_glfw_error.clear();
    GLFWwindow* w = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!w) {
        if (g_open_windows == 0) glfwTerminate();
        std::string m = std::string("cannot open a window for ") + (api == Backend::Gl ? "OpenGL 4.5 core" : "Vulkan") +
                        ": " + (g_last_glfw_error.empty() ? "GLFW gave no reason" : g_last_glfw_error);
        m += api == Backend::Gl ? " (try --backend vulkan, or check the driver with glxinfo)" : " (try --backend gl)";
        return error(m);
    }
    ++g_open_windows;
    return std::unique_ptr<Window>(new Window(w, api));
}

}  // namespace attitude::render
