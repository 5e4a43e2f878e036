// The OpenGL context of the viewer's GLFW window (gl_context.hpp): the one
// context with a window. GlDevice copies each frame into it and present()
// swaps; GLFW opened the GL library itself.

// GLFW's header must not pull in a GL header of its own: gl_api.hpp has them.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <memory>
#include <string>

#include "render/gl_context.hpp"

namespace attitude::render {

namespace {

// The viewer's window (render/window.hpp): GLFW made the context with the
// window, for OpenGL 4.5 core. The window stays the caller's: it must outlive
// the device.
void* glfw_proc(const char* name) {
    return reinterpret_cast<void*>(glfwGetProcAddress(name));
}

class GlfwContext : public Context {
  public:
    static Result<std::unique_ptr<Context>> create(GLFWwindow* window, bool vsync) {
        if (!window)
            return error("OpenGL window: no window (open one with open_window(Backend::Gl))");
        if (glfwGetWindowAttrib(window, GLFW_CLIENT_API) == GLFW_NO_API)
            return error(
                "OpenGL window: the window has no OpenGL context (it was opened for "
                "Vulkan; open it with Backend::Gl)");
        glfwMakeContextCurrent(window);
        glfwSwapInterval(vsync ? 1 : 0);
        return std::unique_ptr<Context>(new GlfwContext(window));
    }
    ~GlfwContext() override {
        if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
    }
    gl::GetProcAddress proc() const override { return &glfw_proc; }
    std::string kind() const override { return "GLFW window"; }
    bool make_current() override {
        if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
        return glfwGetCurrentContext() == window_;
    }
    bool has_window() const override { return true; }
    void window_framebuffer_size(int& width, int& height) const override {
        glfwGetFramebufferSize(window_, &width, &height);
    }
    // GLFW on X11 reports an iconified window's old size, not 0 x 0.
    bool window_hidden() const override {
        return glfwGetWindowAttrib(window_, GLFW_ICONIFIED) == GLFW_TRUE;
    }
    void present() override { glfwSwapBuffers(window_); }

  private:
    explicit GlfwContext(GLFWwindow* w) : window_(w) {}
    GLFWwindow* window_;
};

}  // namespace

Result<std::unique_ptr<Context>> make_glfw_context(GLFWwindow* window, bool vsync) {
    return GlfwContext::create(window, vsync);
}

}  // namespace attitude::render
