// The OSMesa context for the headless OpenGL device (gl_context.hpp): Mesa's
// llvmpipe without a window system or EGL. libOSMesa is opened with dlopen,
// so that a machine without it (Mesa 25.1 removed OSMesa) gets a message
// instead of a loader error.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <memory>
#include <string>
#include <utility>

#include "render/gl_context.hpp"

namespace attitude::render {

namespace {

struct OsMesaLib {
    void* handle = nullptr;
    decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
    decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
    decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
    decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;
    decltype(&OSMesaGetCurrentContext) GetCurrentContext = nullptr;
};
OsMesaLib* osmesa_lib() {
    static OsMesaLib lib;
    return &lib;
}
void* osmesa_proc(const char* name) {
    return reinterpret_cast<void*>(osmesa_lib()->GetProcAddress(name));
}

class OsMesaContext : public Context {
  public:
    static Result<std::unique_ptr<Context>> create() {
        OsMesaLib& o = *osmesa_lib();
        if (!o.handle) {
            o.handle = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
            if (!o.handle)
                return error(
                    "OSMesa is not available (libOSMesa.so.8 not found; install "
                    "libosmesa6, or use EGL)");
            o.CreateContextAttribs = reinterpret_cast<decltype(o.CreateContextAttribs)>(
                dlsym(o.handle, "OSMesaCreateContextAttribs"));
            o.MakeCurrent =
                reinterpret_cast<decltype(o.MakeCurrent)>(dlsym(o.handle, "OSMesaMakeCurrent"));
            o.DestroyContext = reinterpret_cast<decltype(o.DestroyContext)>(
                dlsym(o.handle, "OSMesaDestroyContext"));
            o.GetProcAddress = reinterpret_cast<decltype(o.GetProcAddress)>(
                dlsym(o.handle, "OSMesaGetProcAddress"));
            o.GetCurrentContext = reinterpret_cast<decltype(o.GetCurrentContext)>(
                dlsym(o.handle, "OSMesaGetCurrentContext"));
        }
        if (!o.CreateContextAttribs || !o.MakeCurrent || !o.DestroyContext || !o.GetProcAddress ||
            !o.GetCurrentContext)
            return error(
                "OSMesa: the library lacks OSMesaCreateContextAttribs (needs Mesa 12 or later)");
        const int attributes[] = {OSMESA_FORMAT,
                                  OSMESA_RGBA,
                                  OSMESA_DEPTH_BITS,
                                  0,
                                  OSMESA_PROFILE,
                                  OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION,
                                  4,
                                  OSMESA_CONTEXT_MINOR_VERSION,
                                  5,
                                  0};
        OSMesaContext context = o.CreateContextAttribs(attributes, nullptr);
        if (!context) return error("OSMesa: cannot create an OpenGL 4.5 core context");
        auto self = std::unique_ptr<OsMesaContext>(new OsMesaContext(context));
        // OSMesa needs a buffer to be current; frames go to framebuffer objects.
        if (!self->make_current()) return error("OSMesa: cannot make the context current");
        return std::unique_ptr<Context>(std::move(self));
    }
    ~OsMesaContext() override { osmesa_lib()->DestroyContext(context_); }
    gl::GetProcAddress proc() const override { return &osmesa_proc; }
    std::string kind() const override { return "OSMesa"; }
    bool make_current() override {
        OsMesaLib& o = *osmesa_lib();
        return o.GetCurrentContext() == context_ ||
               o.MakeCurrent(context_, backing_, GL_UNSIGNED_BYTE, 1, 1);
    }

  private:
    explicit OsMesaContext(OSMesaContext c) : context_(c) {}
    OSMesaContext context_;
    unsigned char backing_[4] = {};
};

}  // namespace

Result<std::unique_ptr<Context>> make_osmesa_context() {
    return OsMesaContext::create();
}

}  // namespace attitude::render
