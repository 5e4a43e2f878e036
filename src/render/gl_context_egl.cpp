// EGL contexts for the headless OpenGL device (gl_context.hpp): one on Mesa's
// surfaceless platform, one on the device platform. They share everything but
// how the display is found, so both live here. libEGL is opened with dlopen,
// so that a machine without it gets a message instead of a loader error.
//
// Map: EglLib and load_egl (the entry points); has_extension; EglContext
// (create_surfaceless, create_on_device, and create_on, which both end in);
// the factories at the bottom.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "render/gl_context.hpp"

namespace attitude::render {

namespace {

// EGL's entry points, from libEGL.so.1 at run time.
struct EglLib {
    void* handle = nullptr;
    PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
    PFNEGLINITIALIZEPROC Initialize = nullptr;
    PFNEGLBINDAPIPROC BindAPI = nullptr;
    PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
    PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
    PFNEGLGETCURRENTCONTEXTPROC GetCurrentContext = nullptr;
    PFNEGLGETERRORPROC GetError = nullptr;
    PFNEGLQUERYSTRINGPROC QueryString = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplay = nullptr;  // EGL_EXT_platform_base
};
EglLib* egl_lib() {
    static EglLib lib;
    return &lib;
}
void* egl_proc(const char* name) {
    return reinterpret_cast<void*>(egl_lib()->GetProcAddress(name));
}

// Opens libEGL and loads the entry points both EGL context kinds need. The
// message says what is missing, without naming the context kind.
Result<bool> load_egl() {
    EglLib& e = *egl_lib();
    if (!e.handle) {
        e.handle = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!e.handle)
            return error(
                "EGL is not available (libEGL.so.1 not found; install libegl1 and libegl-mesa0)");
        e.GetProcAddress =
            reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(e.handle, "eglGetProcAddress"));
    }
    if (!e.GetProcAddress) return error("eglGetProcAddress is missing from libEGL.so.1");
    const auto load = [&](auto& f, const char* name) {
        f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(e.GetProcAddress(name));
        return f != nullptr;
    };
    if (!load(e.Initialize, "eglInitialize") || !load(e.BindAPI, "eglBindAPI") ||
        !load(e.CreateContext, "eglCreateContext") ||
        !load(e.DestroyContext, "eglDestroyContext") || !load(e.MakeCurrent, "eglMakeCurrent") ||
        !load(e.GetCurrentContext, "eglGetCurrentContext") || !load(e.GetError, "eglGetError") ||
        !load(e.QueryString, "eglQueryString"))
        return error("the library lacks EGL 1.5 entry points");
    if (!load(e.GetPlatformDisplay, "eglGetPlatformDisplayEXT"))
        return error("EGL_EXT_platform_base is not supported");
    return true;
}

// eglGetPlatformDisplay hands every caller the same EGLDisplay for the same
// platform and device, and eglTerminate would end every context on it. A
// display, once initialised, therefore stays so until the process ends, as
// most EGL programs leave theirs: terminating the last one unloads Mesa's
// driver and LLVM (about 7 ms at the end of every `attitude shot` on these
// machines), and the next device would load them again.

// Whether a space-separated EGL extension string names `extension` exactly
// (EGL_EXT_device_drm is a prefix of EGL_EXT_device_drm_render_node).
bool has_extension(const char* extensions, std::string_view extension) {
    if (!extensions) return false;
    std::string_view rest(extensions);
    while (!rest.empty()) {
        const std::size_t space = rest.find(' ');
        if (rest.substr(0, space) == extension) return true;
        if (space == std::string_view::npos) break;
        rest.remove_prefix(space + 1);
    }
    return false;
}

// A context on an EGL display with no surface at all: frames go to
// framebuffer objects. Two platforms give such a display: Mesa's surfaceless
// platform, and the device platform (EGL_EXT_platform_device), which names a
// GPU, or Mesa's software device, without a window system or a DRM master.
class EglContext : public Context {
  public:
    static Result<std::unique_ptr<Context>> create_surfaceless() {
        const std::string kind = "EGL surfaceless";
        if (auto loaded = load_egl(); !loaded) return error(kind + ": " + loaded.error().message);
        EGLDisplay display = egl_lib()->GetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA,
                                                           EGL_DEFAULT_DISPLAY, nullptr);
        return create_on(display, kind,
                         "no surfaceless display (needs Mesa's EGL_MESA_platform_surfaceless; "
                         "install libegl-mesa0)");
    }

    // The first device that makes an OpenGL 4.5 core context; the error lists
    // what each device said.
    static Result<std::unique_ptr<Context>> create_on_device() {
        const std::string kind = "EGL device";
        if (auto loaded = load_egl(); !loaded) return error(kind + ": " + loaded.error().message);
        EglLib& e = *egl_lib();
        const char* client = e.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        for (const char* needed :
             {"EGL_EXT_platform_device", "EGL_EXT_device_enumeration", "EGL_EXT_device_query"})
            if (!has_extension(client, needed))
                return error(kind + ": this EGL lacks " + std::string(needed) +
                             " (Mesa 19.2 or later has it)");
        auto query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(e.GetProcAddress("eglQueryDevicesEXT"));
        auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
            e.GetProcAddress("eglQueryDeviceStringEXT"));
        if (!query_devices || !query_device_string)
            return error(kind + ": eglQueryDevicesEXT or eglQueryDeviceStringEXT is missing");
        EGLDeviceEXT devices[16];
        EGLint count = 0;
        if (!query_devices(16, devices, &count) || count == 0)
            return error(kind +
                         ": the device platform lists no devices (install libegl-mesa0 and "
                         "libgl1-mesa-dri for Mesa's software device, or try --gl-context egl "
                         "or osmesa)");
        std::string tried;
        for (EGLint i = 0; i < count; ++i) {
            // A name a person recognises: Mesa's software device (llvmpipe),
            // or the DRM node of a GPU.
            const char* extensions = query_device_string(devices[i], EGL_EXTENSIONS);
            std::string name = "device " + std::to_string(i);
            if (has_extension(extensions, "EGL_MESA_device_software")) {
                name = "software";
            } else if (has_extension(extensions, "EGL_EXT_device_drm")) {
                if (const char* file = query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT))
                    name = file;
            }
            EGLDisplay display = e.GetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
            auto made =
                create_on(display, kind + " (" + name + ")",
                          "cannot initialise the display (a GPU's needs read-write access to "
                          "/dev/dri/renderD*: add the user to the render group, or try "
                          "--gl-context egl or osmesa)");
            if (made) return made;
            tried += (tried.empty() ? "" : "; ") + made.error().message;
        }
        return error(tried);
    }

    ~EglContext() override {
        EglLib& e = *egl_lib();
        // Another device's context, current now, stays current.
        if (e.GetCurrentContext() == context_)
            e.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        e.DestroyContext(display_, context_);
    }
    gl::GetProcAddress proc() const override { return &egl_proc; }
    std::string kind() const override { return kind_; }
    bool make_current() override {
        EglLib& e = *egl_lib();
        return e.GetCurrentContext() == context_ ||
               e.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    }

  private:
    EglContext(EGLDisplay d, EGLContext c, std::string kind)
        : display_(d), context_(c), kind_(std::move(kind)) {}

    static Result<std::unique_ptr<Context>> create_on(EGLDisplay display, const std::string& kind,
                                                      const char* no_display) {
        EglLib& e = *egl_lib();
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !e.Initialize(display, &major, &minor))
            return error(kind + ": " + no_display);
        if (!e.BindAPI(EGL_OPENGL_API))
            return error(kind + ": desktop OpenGL is not supported by this EGL");
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
        EGLContext context =
            e.CreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
        if (context == EGL_NO_CONTEXT)
            return error(kind +
                         ": cannot create an OpenGL 4.5 core context (install libgl1-mesa-dri for "
                         "llvmpipe)");
        if (!e.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            e.DestroyContext(display, context);
            return error(kind +
                         ": cannot make the context current without a surface (needs "
                         "EGL_KHR_surfaceless_context)");
        }
        return std::unique_ptr<Context>(new EglContext(display, context, kind));
    }

    EGLDisplay display_;
    EGLContext context_;
    std::string kind_;
};

}  // namespace

Result<std::unique_ptr<Context>> make_egl_surfaceless_context() {
    return EglContext::create_surfaceless();
}

Result<std::unique_ptr<Context>> make_egl_device_context() {
    return EglContext::create_on_device();
}

}  // namespace attitude::render
