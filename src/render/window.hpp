// The viewer's window: GLFW, opened for one backend. The backend's window
// device (create_window_device in render/backend.hpp) then draws into it; the
// viewer reads input from it.
#pragma once

#include <memory>
#include <string>

#include "core/result.hpp"
#include "render/backend.hpp"

struct GLFWwindow;

namespace attitude::render {

struct WindowOptions {
    std::string title = "attitude";
    int width = 1600, height = 900;  // screen coordinates (GLFW scales on high DPI)
    bool visible = true;
};

// Owns the GLFW window, and GLFW itself while any window is open.
class Window {
  public:
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return window_; }
    Backend api() const { return api_; }
    // The size in pixels (what a frame should be drawn at), and in screen
    // coordinates (what the mouse reports).
    void framebuffer_size(int& width, int& height) const;
    void window_size(int& width, int& height) const;
    bool should_close() const;

  private:
    friend Result<std::unique_ptr<Window>> open_window(Backend, const WindowOptions&);
    Window(GLFWwindow* w, Backend api) : window_(w), api_(api) {}
    GLFWwindow* window_;
    Backend api_;
};

// With the backend's window hints (render/backend.cpp; OpenGL: a 4.5 core
// context, which the GL device makes current; Vulkan: no client API, and
// GLFW must find a Vulkan loader). No display, no GLFW support for the API,
// or a backend that draws headless only: an error that says so and what to
// try (attitude shot renders headless), for an exit status of 1.
Result<std::unique_ptr<Window>> open_window(Backend api, const WindowOptions& options = {});

}  // namespace attitude::render
