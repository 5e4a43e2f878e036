// X11 MIT-SHM presentation (x11_shm_present.hpp says why): the checks that
// decide whether it can be used, the shared segment and its XImage (made
// again for a new size), and the put of each frame.
#include "render/x11_shm_present.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
#include <sys/ipc.h>
#include <sys/shm.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace attitude::render {

void rgba_to_x11_bgrx(const std::uint8_t* rgba, std::uint8_t* bgrx, std::size_t count) {
    // One little-endian word at a time, which compilers vectorise: r (bits
    // 0-7) and b (16-23) change places, g stays, and the top byte is opaque
    // alpha (a 24-bit visual ignores it; a 32-bit one would show the frame's
    // alpha to a compositor).
    for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t p;
        std::memcpy(&p, rgba + 4 * i, 4);
        p = 0xff000000u | (p & 0x0000ff00u) | ((p & 0xffu) << 16) | ((p >> 16) & 0xffu);
        std::memcpy(bgrx + 4 * i, &p, 4);
    }
}

namespace {

// Xlib reports a failed request through a process-wide handler, whose default
// exits. While a request that may fail is checked, this one notes the error
// instead; the previous handler (GLFW's, or Xlib's) is put back after.
int g_trapped_error = 0;
int note_x_error(Display*, XErrorEvent* e) {
    g_trapped_error = e->error_code;
    return 0;
}

}  // namespace

struct X11ShmPresenter::Impl {
    GLFWwindow* glfw_window = nullptr;
    Display* display = nullptr;
    Window window = 0;
    Visual* visual = nullptr;
    int depth = 0;
    GC gc = nullptr;
    XShmSegmentInfo segment{};
    XImage* image = nullptr;
    bool attached = false;
    bool put_pending = false;  // a put the server may still be copying from the segment
    std::chrono::steady_clock::duration refresh{};  // zero: not paced
    std::chrono::steady_clock::time_point last_put{};

    ~Impl() {
        drop_image();
        if (gc) XFreeGC(display, gc);
    }

    void drop_image() {
        if (put_pending) XSync(display, False);
        put_pending = false;
        if (attached) {
            XShmDetach(display, &segment);
            XSync(display, False);
            attached = false;
        }
        if (image) {
            image->data = nullptr;  // the segment's, not Xlib's to free
            XDestroyImage(image);
            image = nullptr;
        }
        if (segment.shmaddr && segment.shmaddr != reinterpret_cast<char*>(-1))
            shmdt(segment.shmaddr);
        segment = {};
    }

    // A segment and XImage of width x height, attached by the server. The
    // segment is marked for removal once attached, so nothing is left behind
    // when the process ends, however it ends.
    Result<bool> make_image(int width, int height) {
        drop_image();
        image =
            XShmCreateImage(display, visual, static_cast<unsigned>(depth), ZPixmap, nullptr,
                            &segment, static_cast<unsigned>(width), static_cast<unsigned>(height));
        if (!image)
            return error("X11: XShmCreateImage failed for " + std::to_string(width) + "x" +
                         std::to_string(height));
        if (image->bits_per_pixel != 32 || image->byte_order != LSBFirst) {
            drop_image();
            return error("X11: the window's image format is not 32-bit little-endian");
        }
        const std::size_t bytes =
            static_cast<std::size_t>(image->bytes_per_line) * static_cast<std::size_t>(height);
        segment.shmid = shmget(IPC_PRIVATE, bytes, IPC_CREAT | 0600);
        if (segment.shmid < 0) {
            const int e = errno;
            drop_image();
            return error("X11: shmget of " + std::to_string(bytes) +
                         " bytes failed: " + std::strerror(e));
        }
        segment.shmaddr = static_cast<char*>(shmat(segment.shmid, nullptr, 0));
        if (segment.shmaddr == reinterpret_cast<char*>(-1)) {
            const int e = errno;
            shmctl(segment.shmid, IPC_RMID, nullptr);
            drop_image();
            return error(std::string("X11: shmat failed: ") + std::strerror(e));
        }
        image->data = segment.shmaddr;
        segment.readOnly = True;  // the server only reads it
        XSync(display, False);
        g_trapped_error = 0;
        XErrorHandler previous = XSetErrorHandler(note_x_error);
        const Bool sent = XShmAttach(display, &segment);
        XSync(display, False);
        XSetErrorHandler(previous);
        shmctl(segment.shmid, IPC_RMID, nullptr);  // goes when both sides detach
        if (!sent || g_trapped_error != 0) {
            drop_image();
            return error("X11: the X server could not attach the shared memory (X error " +
                         std::to_string(g_trapped_error) +
                         "; a display on another machine cannot share memory)");
        }
        attached = true;
        return true;
    }
};

X11ShmPresenter::X11ShmPresenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
X11ShmPresenter::~X11ShmPresenter() = default;

std::unique_ptr<X11ShmPresenter> X11ShmPresenter::open(GLFWwindow* window, bool unless_dri3,
                                                       bool pace_to_display, std::string& why_not) {
    // GLFW 3.3 is built for one window system; Debian's libglfw3 for X11.
    Display* display = window ? glfwGetX11Display() : nullptr;
    const Window xwindow = display ? glfwGetX11Window(window) : 0;
    if (!display || !xwindow) {
        why_not = "the window is not an X11 window";
        return nullptr;
    }
    // Asked first by name: XShmQueryVersion prints "extension missing" on a
    // server without it.
    int opcode = 0, event = 0, err = 0;
    int major = 0, minor = 0;
    Bool pixmaps = False;
    if (!XQueryExtension(display, "MIT-SHM", &opcode, &event, &err) ||
        !XShmQueryVersion(display, &major, &minor, &pixmaps)) {
        why_not = "the X server has no MIT-SHM extension";
        return nullptr;
    }
    if (unless_dri3 && XQueryExtension(display, "DRI3", &opcode, &event, &err)) {
        why_not = "the X server has DRI3, with which the driver's own presentation shares memory";
        return nullptr;
    }
    XWindowAttributes attributes{};
    if (!XGetWindowAttributes(display, xwindow, &attributes) || !attributes.visual) {
        why_not = "the window's attributes could not be read";
        return nullptr;
    }
    const Visual* v = attributes.visual;
    if ((attributes.depth != 24 && attributes.depth != 32) || v->red_mask != 0xff0000ul ||
        v->green_mask != 0xff00ul || v->blue_mask != 0xfful) {
        why_not =
            "the window's visual is not 24- or 32-bit TrueColor with 8-bit red, green and blue";
        return nullptr;
    }
    auto impl = std::make_unique<Impl>();
    impl->glfw_window = window;
    impl->display = display;
    impl->window = xwindow;
    impl->visual = attributes.visual;
    impl->depth = attributes.depth;
    if (pace_to_display) {
        const GLFWvidmode* mode =
            glfwGetPrimaryMonitor() ? glfwGetVideoMode(glfwGetPrimaryMonitor()) : nullptr;
        const int hz = mode && mode->refreshRate > 0 ? mode->refreshRate : 60;
        impl->refresh = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(1.0 / hz));
    }
    impl->gc = XCreateGC(display, xwindow, 0, nullptr);
    if (!impl->gc) {
        why_not = "XCreateGC failed";
        return nullptr;
    }
    // One small segment now, so that a server that cannot attach (a display
    // on another machine) is found before the first frame, not at it.
    if (auto made = impl->make_image(16, 16); !made) {
        why_not = made.error().message;
        return nullptr;
    }
    return std::unique_ptr<X11ShmPresenter>(new X11ShmPresenter(std::move(impl)));
}

Result<bool> X11ShmPresenter::present(const std::uint8_t* rgba, int width, int height) {
    Impl& m = *impl_;
    if (width <= 0 || height <= 0 || !rgba) return true;
    // The window's size now: a frame of another size is scaled to fill it,
    // as the swapchain's blit does (nearest texel here: the viewer draws at
    // the window's size, so this is only a frame caught mid-resize).
    int window_width = 0, window_height = 0;
    glfwGetFramebufferSize(m.glfw_window, &window_width, &window_height);
    if (window_width <= 0 || window_height <= 0) return true;  // minimised: nothing to show
    if (!m.image || m.image->width != window_width || m.image->height != window_height) {
        if (auto made = m.make_image(window_width, window_height); !made) return made.error();
    }
    // The server has long copied the last frame (a frame ago); the round
    // trip makes sure before the segment is written again.
    if (m.put_pending) XSync(m.display, False);
    m.put_pending = false;
    const auto frame_row = static_cast<std::size_t>(width) * 4;
    const auto window_row = static_cast<std::size_t>(m.image->bytes_per_line);
    auto* segment = reinterpret_cast<std::uint8_t*>(m.image->data);
    if (width == window_width && height == window_height) {
        for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y)
            rgba_to_x11_bgrx(rgba + y * frame_row, segment + y * window_row,
                             static_cast<std::size_t>(width));
    } else {
        std::vector<std::uint8_t> row(static_cast<std::size_t>(window_width) * 4);
        for (int y = 0; y < window_height; ++y) {
            const std::uint8_t* from =
                rgba + static_cast<std::size_t>(y * height / window_height) * frame_row;
            for (int x = 0; x < window_width; ++x)
                std::memcpy(&row[static_cast<std::size_t>(x) * 4],
                            from + static_cast<std::size_t>(x * width / window_width) * 4, 4);
            rgba_to_x11_bgrx(row.data(), segment + static_cast<std::size_t>(y) * window_row,
                             row.size() / 4);
        }
    }
    if (m.refresh.count() > 0) std::this_thread::sleep_until(m.last_put + m.refresh);
    m.last_put = std::chrono::steady_clock::now();
    XShmPutImage(m.display, m.window, m.gc, m.image, 0, 0, 0, 0,
                 static_cast<unsigned>(window_width), static_cast<unsigned>(window_height), False);
    XFlush(m.display);
    m.put_pending = true;
    return true;
}

}  // namespace attitude::render
