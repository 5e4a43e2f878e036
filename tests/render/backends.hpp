// What the headless render tests share, whichever backend they run on: the
// backend under test (render::Backend, named "gl" and "vulkan" as the ctest
// names and labels spell it), a headless device with the aircraft on it (Headless),
// the spec most tests start from, and the image comparisons.
//
// Used by test_render.cpp (the checks that run on both backends, one
// GoogleTest suite parameterised by Backend) and by test_gl_render.cpp and
// test_vk_render.cpp (the checks that belong to one backend only).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <string>
#include <utility>

#include "core/orientation_spec.hpp"
#include "frame_painter.hpp"
#include "model/gltf_loader.hpp"
#include "render/backend.hpp"

namespace attitude::render {

// The backends a test runs on; backend_id ("gl", "vulkan") is the suffix of
// a parameterised test's name and its ctest label (tests/render/CMakeLists.txt).
inline constexpr std::array<Backend, 2> kBackends{Backend::Gl, Backend::Vulkan};

// GoogleTest prints a parameter with this.
inline void PrintTo(Backend backend, std::ostream* os) {
    *os << backend_id(backend);
}

inline model::Model load_aircraft() {
    model::LoadOptions o;
    o.placement = ModelPlacement::Fit;
    auto m = model::load_gltf(ATTITUDE_AIRCRAFT, o);
    EXPECT_TRUE(m.ok()) << m.error().message;
    return m.ok() ? std::move(m).value() : model::Model{};
}

// Five methods from `from` to `to` in a 320x180 frame, everything else the
// default Scenario's.
inline FrameSpec make_spec(const char* from, const char* to) {
    FrameSpec s;
    s.from = *parse_orientation_spec(from);
    s.to = *parse_orientation_spec(to);
    s.methods.assign(kFiveMethods.begin(), kFiveMethods.end());
    s.width = 320;
    s.height = 180;
    return s;
}

// How many pixels differ in some channel by more than `threshold`.
inline int differing(const Image& a, const Image& b, int threshold = 0) {
    int n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); i += 4)
        for (int c = 0; c < 4; ++c)
            if (std::abs(int(a.rgba[i + std::size_t(c)]) - int(b.rgba[i + std::size_t(c)])) >
                threshold) {
                ++n;
                break;
            }
    return n;
}

inline int max_difference(const Image& a, const Image& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

// One white triangle, its corners x, y, z each.
inline MeshUpload triangle(std::array<float, 9> xyz, bool double_sided = true) {
    MeshUpload up;
    for (int v = 0; v < 3; ++v)
        up.vertices.push_back(
            {{xyz[std::size_t(3 * v)], xyz[std::size_t(3 * v + 1)], xyz[std::size_t(3 * v + 2)]},
             {0, 0, -1},
             {1, 1, 1, 1},
             {0, 0}});
    up.indices = {0, 1, 2};
    up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, double_sided}};
    return up;
}

// A headless device of one backend with the aircraft (fit to the unit cube)
// loaded and a FramePainter drawing on it. Members in this order: the painter
// goes first, the device last.
struct Headless {
    std::unique_ptr<Device> device;
    model::Model model;
    std::unique_ptr<FramePainter> frame;
    // Vulkan: the validation messages reported as failures so far.
    std::size_t messages_reported = 0;

    // The device, or a fatal failure (and null) saying why there is none.
    static std::unique_ptr<Headless> open(Backend backend) {
        auto d = create_headless(backend);
        EXPECT_TRUE(d.ok()) << backend_id(backend) << ": " << d.error().message;
        if (!d.ok()) return nullptr;
        auto h = std::make_unique<Headless>();
        h->device = std::move(d).value();
        h->model = load_aircraft();
        auto f = FramePainter::create(*h->device, h->model);
        EXPECT_TRUE(f.ok()) << f.error().message;
        if (!f.ok()) return nullptr;
        h->frame = std::make_unique<FramePainter>(std::move(f).value());
        return h;
    }

    // Reports the validation messages (Vulkan; none on OpenGL) not reported
    // yet as failures. Debug builds run every Vulkan device under the
    // validation layer.
    void report_validation_messages() {
        const auto messages = vulkan_validation_messages(*device);
        for (; messages_reported < messages.size(); ++messages_reported)
            ADD_FAILURE() << messages[messages_reported];
    }

    Image render(const FrameSpec& s) {
        auto image = frame->render(s);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }

    // One mesh drawn into a w x h frame cleared to black, into `viewport`
    // (the whole frame when it has no width).
    Image draw_one(MeshId mesh, const DrawUniforms& u, const DrawState& state, int w, int h,
                   int samples = 1, Rect viewport = {}) {
        EXPECT_TRUE(device->begin_frame(w, h, samples, {0, 0, 0, 1}).ok());
        device->set_viewport(viewport.width ? viewport : Rect{0, 0, w, h});
        device->draw_mesh(mesh, u, state);
        auto ended = device->end_frame();
        EXPECT_TRUE(ended.ok()) << ended.error().message;
        auto image = device->read_pixels();
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
};

}  // namespace attitude::render
