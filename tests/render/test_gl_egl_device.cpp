// The EGL device platform (GlContextKind::EglDevice): a context without a
// window system or a surfaceless display, and the same frame as EGL
// surfaceless when both are the same driver (Mesa's software device is
// llvmpipe, as surfaceless is). ctest label "gl".
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "core/orientation_spec.hpp"
#include "frame_painter.hpp"
#include "model/gltf_loader.hpp"

namespace attitude::render {
namespace {

// Asked of libEGL directly, not through the code under test: whether this
// machine offers the device platform at all. Empty when it does; else why not.
std::string device_platform_missing() {
    void* egl = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!egl) return "libEGL.so.1 is not installed";
    auto get_proc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(egl, "eglGetProcAddress"));
    auto query_string =
        get_proc ? reinterpret_cast<PFNEGLQUERYSTRINGPROC>(get_proc("eglQueryString")) : nullptr;
    if (!query_string) return "libEGL.so.1 has no eglQueryString";
    const char* client = query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string extensions = std::string(" ") + (client ? client : "") + " ";
    for (const char* needed :
         {"EGL_EXT_platform_device", "EGL_EXT_device_enumeration", "EGL_EXT_device_query"})
        if (extensions.find(std::string(" ") + needed + " ") == std::string::npos)
            return std::string("this libEGL lacks ") + needed;
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(get_proc("eglQueryDevicesEXT"));
    EGLint count = 0;
    if (!query_devices || !query_devices(0, nullptr, &count) || count == 0)
        return "the EGL device platform lists no devices";
    return "";
}

FrameSpec aircraft_frame() {
    FrameSpec s;
    s.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    s.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    s.methods.assign(kFiveMethods.begin(), kFiveMethods.end());
    s.width = 320;
    s.height = 180;
    return s;
}

struct Rendered {
    Image image;
    DeviceInfo info;
};
Rendered render_with(GlContextKind kind, const model::Model& model) {
    auto device = create_gl_headless(kind);
    EXPECT_TRUE(device.ok()) << device.error().message;
    if (!device) return {};
    auto frames = FramePainter::create(**device, model);
    EXPECT_TRUE(frames.ok()) << frames.error().message;
    if (!frames) return {};
    auto image = frames->render(aircraft_frame());
    EXPECT_TRUE(image.ok()) << image.error().message;
    return {image.ok() ? std::move(image).value() : Image{}, (*device)->info()};
}

TEST(GlEglDevice, MakesAContextAndDrawsWhatSurfacelessDraws) {
    if (const std::string missing = device_platform_missing(); !missing.empty())
        GTEST_SKIP() << "the EGL device platform is not available here: " << missing;
    model::LoadOptions o;
    o.placement = ModelPlacement::Fit;
    auto model = model::load_gltf(ATTITUDE_AIRCRAFT, o);
    ASSERT_TRUE(model.ok()) << model.error().message;

    // One device at a time: each makes its context current on this thread.
    const Rendered on_device = render_with(GlContextKind::EglDevice, *model);
    ASSERT_EQ(on_device.image.width, 320);
    EXPECT_EQ(on_device.info.context.rfind("EGL device (", 0), 0u) << on_device.info.context;
    EXPECT_NE(on_device.info.version.find("4.5"), std::string::npos) << on_device.info.version;
    std::cout << "EGL device: " << on_device.info.context << " | " << on_device.info.renderer
              << "\n";
    const Rendered surfaceless = render_with(GlContextKind::Egl, *model);
    ASSERT_EQ(surfaceless.image.width, 320);
    EXPECT_EQ(surfaceless.info.context, "EGL surfaceless");

    // The frame is not empty: the aircraft covers part of it.
    int not_background = 0;
    for (int y = 0; y < 180; ++y)
        for (int x = 0; x < 320; ++x)
            if (std::memcmp(on_device.image.pixel(x, y), on_device.image.pixel(0, 0), 4) != 0)
                ++not_background;
    EXPECT_GT(not_background, 320 * 180 / 20);
    if (on_device.info.renderer != surfaceless.info.renderer)
        GTEST_SKIP() << "the device (" << on_device.info.renderer
                     << ") is another driver than surfaceless (" << surfaceless.info.renderer
                     << "): the same pixels are not expected";
    EXPECT_EQ(on_device.image.rgba, surfaceless.image.rgba)
        << "the same " << surfaceless.info.renderer << " behind both";
}

}  // namespace
}  // namespace attitude::render
