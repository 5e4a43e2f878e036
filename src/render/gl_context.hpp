// The OpenGL contexts a GlDevice (gl_device.cpp) draws through: what a device
// needs of one, and a factory for each kind. One kind per file, so that each
// can be read alone: EGL, surfaceless and on the device platform
// (gl_context_egl.cpp), OSMesa (gl_context_osmesa.cpp), both headless and
// opened with dlopen, and the viewer's GLFW window (gl_context_glfw.cpp).
// create_gl_headless and create_gl_window (render/device.hpp) choose among
// them.
#pragma once

#include <memory>
#include <string>

#include "core/result.hpp"
#include "render/gl_api.hpp"

struct GLFWwindow;  // the viewer's window (render/window.hpp); no GLFW header here

namespace attitude::render {

// Where the GL entry points come from, and, for a window, where the frame is
// shown. Headless contexts have no window: their frames are only read back.
//
// One thread per device (device.hpp): a GL context is current on one thread at
// a time, and each device's entry points make its own context current first
// (make_current), so that two devices on that thread do not draw into each
// other's objects.
class Context {
  public:
    virtual ~Context() = default;
    virtual gl::GetProcAddress proc() const = 0;
    virtual std::string kind() const = 0;
    // Makes the context current on this thread; a no-op (one query) when it
    // already is. False when the driver refuses.
    virtual bool make_current() = 0;
    virtual bool has_window() const { return false; }
    // The window's default framebuffer, in pixels.
    virtual void window_framebuffer_size(int& width, int& height) const { width = height = 0; }
    // Whether the window is minimised (iconified): nothing to show then.
    virtual bool window_hidden() const { return false; }
    virtual void present() {}
};

// Each makes its context current on this thread. The messages start with the
// context's kind ("EGL surfaceless: ...", "OSMesa ...", "OpenGL window: ...").

// A context on Mesa's surfaceless EGL platform: no window system, no surface.
Result<std::unique_ptr<Context>> make_egl_surfaceless_context();
// A context on the EGL device platform (EGL_EXT_platform_device): the first
// device that makes one; the error lists what each device said.
Result<std::unique_ptr<Context>> make_egl_device_context();
// An OSMesa context (libOSMesa, Mesa's llvmpipe).
Result<std::unique_ptr<Context>> make_osmesa_context();
// The context GLFW made with `window` (opened with Backend::Gl), which
// stays the caller's and must outlive the device; vsync sets the swap
// interval.
Result<std::unique_ptr<Context>> make_glfw_context(GLFWwindow* window, bool vsync);

}  // namespace attitude::render
