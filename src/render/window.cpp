// GLFW windows for the viewer (render/window.hpp).
#include "render/window.hpp"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace attitude::render {

namespace {

int g_open_windows = 0;
std::string g_last_glfw_error;

void remember_glfw_error(int, const char* description) {
    g_last_glfw_error = description ? description : "?";
}

}  // namespace

Window::~Window() {
    glfwDestroyWindow(window_);
    if (--g_open_windows == 0) glfwTerminate();
}

void Window::framebuffer_size(int& width, int& height) const {
    glfwGetFramebufferSize(window_, &width, &height);
}
void Window::window_size(int& width, int& height) const {
    glfwGetWindowSize(window_, &width, &height);
}
bool Window::should_close() const {
    return glfwWindowShouldClose(window_) != 0;
}

Result<std::unique_ptr<Window>> open_window(Backend api, const WindowOptions& options) {
    const BackendInfo& backend = backend_info(api);
    if (!backend.window_hints)
        return error("cannot open a window for " + backend.name + ": it draws headless only");
    glfwSetErrorCallback(&remember_glfw_error);
    if (g_open_windows == 0) {
        g_last_glfw_error.clear();
        if (!glfwInit()) {
            const char* display = std::getenv("DISPLAY");
            const char* wayland = std::getenv("WAYLAND_DISPLAY");
            std::string m =
                "cannot open a window: GLFW could not start (" + g_last_glfw_error + ")";
            if ((!display || !*display) && (!wayland || !*wayland))
                m += "; no display: DISPLAY is not set (run under a desktop, or xvfb-run; "
                     "'attitude shot' renders without one)";
            return error(m);
        }
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR,
                   GLFW_TRUE);  // high DPI: the window grows with the monitor's scale
    // The client API and the rest are the backend's own (render/backend.cpp).
    if (auto hinted = backend.window_hints(); !hinted) {
        if (g_open_windows == 0) glfwTerminate();
        return hinted.error();
    }
    g_last_glfw_error.clear();
    GLFWwindow* w =
        glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!w) {
        if (g_open_windows == 0) glfwTerminate();
        std::string m = "cannot open a window for " + backend.name + ": " +
                        (g_last_glfw_error.empty() ? "GLFW gave no reason" : g_last_glfw_error);
        if (!backend.window_advice.empty()) m += " (" + backend.window_advice + ")";
        return error(m);
    }
    ++g_open_windows;
    return std::unique_ptr<Window>(new Window(w, api));
}

}  // namespace attitude::render
