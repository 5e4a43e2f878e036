// Frames shown in an X11 window through MIT-SHM shared memory: how the Vulkan
// window device presents when its device is a CPU one (lavapipe) and the X
// server lacks DRI3 (Xvfb, Xvnc, most remote desktops).
//
// Why: Mesa's X11 WSI (22.3, and still in 26.x) gives a software device
// MIT-SHM only when the server also has DRI3 and Present; without DRI3 every
// vkQueuePresentKHR writes the whole frame down the X socket with PutImage
// and waits for it, 14 ms of a 46 ms frame at 1600x900 (tools/bench/README.md,
// "Vulkan present"). Shared memory needs no DRI3: the server copies from a
// segment both processes map, as Mesa's GLX software path (drisw) already
// does for the OpenGL viewer. The Vulkan frame is then a headless frame, read
// back as `attitude shot` reads it, and this puts the read-back pixels on the
// window.
//
// No X11 header here: the Display, window, visual, GC and XImage are behind
// the pointer to Impl (x11_shm_present.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/result.hpp"

struct GLFWwindow;

namespace attitude::render {

class X11ShmPresenter {
  public:
    // A presenter for `window`, or null with `why_not` saying why it cannot
    // be used: not an X11 window, no MIT-SHM, a visual other than 24- or
    // 32-bit TrueColor, or a server that cannot attach the segment (a remote
    // display). With `unless_dri3`, also null when the server has DRI3 (the
    // driver's own presentation then shares memory too). With
    // `pace_to_display`, presents are at least a refresh of the primary
    // monitor apart (60 Hz when it does not say): what vsync asks for, as far
    // as a server without a vblank to wait on allows.
    static std::unique_ptr<X11ShmPresenter> open(GLFWwindow* window, bool unless_dri3,
                                                 bool pace_to_display, std::string& why_not);
    ~X11ShmPresenter();
    X11ShmPresenter(const X11ShmPresenter&) = delete;
    X11ShmPresenter& operator=(const X11ShmPresenter&) = delete;

    // Shows width x height pixels in the window: sRGB-encoded RGBA8, rows top
    // first, tightly packed (a Vulkan read-back); a frame of another size than
    // the window's framebuffer is scaled to fill it (nearest). The server
    // copies them after this returns; the next present waits for that copy
    // before it writes the segment again. A new size makes a new segment.
    Result<bool> present(const std::uint8_t* rgba, int width, int height);

  private:
    struct Impl;
    explicit X11ShmPresenter(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// `count` RGBA8 pixels (r first) to X11 TrueColor ZPixmap pixels of a
// little-endian server (b first, then g, r, and opaque alpha): r and b swap.
// Declared for the unit test.
void rgba_to_x11_bgrx(const std::uint8_t* rgba, std::uint8_t* bgrx, std::size_t count);

}  // namespace attitude::render
