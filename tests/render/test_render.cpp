// Headless rendering on Mesa, the same checks on both backends: OpenGL on
// llvmpipe and Vulkan on lavapipe. The GPU runs the library's pipeline, the
// frame shows the keys where they belong, and the conventions hold (the y
// direction and top-left viewports, winding, depth, MSAA, transparency, sRGB,
// determinism). One suite, Render, parameterised by the backend
// (backends.hpp): ctest runs Backends/Render.<check>/gl with label "gl" and
// Backends/Render.<check>/vulkan with label "vulkan"
// (tests/render/CMakeLists.txt, which discovers only those two: a test here
// must be one of Backends' instances). What only one backend has is in
// test_gl_render.cpp and test_vk_render.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "backends.hpp"
#include "core/scenario.hpp"
#include "read_frame.hpp"
#include "scene/shot.hpp"

namespace attitude::render {
namespace {

// Each backend's device is opened by the first test that runs on it and
// closed after the suite. Under ctest every test is a process of its own, so
// a process opens one device; the whole executable run at once opens both.
class Render : public ::testing::TestWithParam<Backend> {
  protected:
    static void TearDownTestSuite() {
        for (auto& h : headless_)
            h.reset();
    }
    void SetUp() override {
        auto& h = headless_[GetParam().index()];
        if (!h) h = Headless::open(GetParam());
        ASSERT_NE(h, nullptr) << "no " << backend_id(GetParam()) << " device";
        h_ = h.get();
    }
    // Every test here runs under the validation layer in Debug builds
    // (Vulkan): a message fails the test that caused it.
    void TearDown() override {
        if (h_) h_->report_validation_messages();
    }

    Device& device() { return *h_->device; }
    const model::Model& model() { return h_->model; }
    static FrameSpec spec(const char* from, const char* to) { return make_spec(from, to); }
    Image render(const FrameSpec& s) { return h_->render(s); }
    Image draw_one(MeshId mesh, const DrawUniforms& u, const DrawState& state, int w, int h,
                   int samples = 1, Rect viewport = {}) {
        return h_->draw_one(mesh, u, state, w, h, samples, viewport);
    }

  private:
    static inline std::array<std::unique_ptr<Headless>, kBackends.size()> headless_;
    Headless* h_ = nullptr;
};

// The vertex shader's clip-space output, read back from the GPU (transform
// feedback in OpenGL, a storage buffer written by shaders/capture.vert in
// Vulkan), equals the library's double-precision chain to float precision.
TEST_P(Render, VertexShaderRunsTheLibrarysPipeline) {
    // Vulkan's draws run with flags.z = -1 (the one place the y direction is
    // handled: Vulkan's framebuffer y points down where OpenGL's points up),
    // so there the GPU's clip y is the library's negated; OpenGL's is the
    // library's as it is.
    const double clip_y_sign = GetParam() == Backend::Vulkan ? -1.0 : 1.0;
    MeshUpload up;
    for (const auto& p : model().primitives)
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y,
            mv.position[2] = p.positions[v].z;
            mv.normal[1] = 1;
            up.vertices.push_back(mv);
        }
    up.indices = {0, 1, 2};
    up.parts = {MeshPart{}};
    auto mesh = device().create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Rect vp{0, 0, 640, 360};
    for (Method m : kAllMethods) {
        for (double t : {0.0, 0.37, 1.0}) {
            const Mat3 r = interpolate(m, s.from, s.to, t, s.options).matrix;
            const StageMatrices st = stage_matrices(s, vp, r);
            auto clip = device().capture_clip_positions(*mesh, draw_uniforms(st, s));
            ASSERT_TRUE(clip.ok()) << clip.error().message;
            ASSERT_EQ(clip->size(), up.vertices.size());
            double worst = 0;
            for (std::size_t v = 0; v < up.vertices.size(); ++v) {
                const MeshVertex& mv = up.vertices[v];
                const PipelinePoint cpu = run_pipeline(
                    st, {640, 360},
                    {static_cast<double>(mv.position[0]), static_cast<double>(mv.position[1]),
                     static_cast<double>(mv.position[2])});
                const auto& g = (*clip)[v];
                const double scale = std::max(1.0, std::fabs(cpu.clip.w));
                const double expected[4] = {cpu.clip.x, clip_y_sign * cpu.clip.y, cpu.clip.z,
                                            cpu.clip.w};
                for (int k = 0; k < 4; ++k)
                    worst =
                        std::max(worst, std::fabs(double(g[std::size_t(k)]) - expected[k]) / scale);
            }
            EXPECT_LT(worst, 2e-6) << method_id(m) << " t=" << t;
        }
    }
}

// NDC y up is the image's top, and a viewport rect (top-left origin) lands
// where it says: the y convention end to end.
TEST_P(Render, NdcUpIsTheTopOfTheImageAndViewportsAreTopLeftBased) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    StageMatrices identity;
    // Everything above y_ndc = 0.2, across the whole width.
    auto upper = device().create_mesh(triangle({-3, 0.2f, 0.5f, 3, 0.2f, 0.5f, 0, 3, 0.5f}));
    ASSERT_TRUE(upper.ok());
    const auto lit_rows = [](const Image& im, int x0, int x1) {
        int top = im.height, bottom = -1;
        for (int y = 0; y < im.height; ++y)
            for (int x = x0; x < x1; ++x)
                if (im.pixel(x, y)[0] > 0) top = std::min(top, y), bottom = std::max(bottom, y);
        return std::pair{top, bottom};
    };
    const Image whole = draw_one(
        *upper, draw_uniforms(identity, s),
        DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false},
        64, 64);
    const auto [top, bottom] = lit_rows(whole, 0, 64);
    EXPECT_EQ(top, 0);
    EXPECT_LE(bottom, 26);  // y_ndc >= 0.2 is y_s <= 25.6
    // The same triangle in the top-left quarter of a 64x64 frame.
    const Image quarter = draw_one(
        *upper, draw_uniforms(identity, s),
        DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false},
        64, 64, 1, {0, 0, 32, 32});
    const auto [qtop, qbottom] = lit_rows(quarter, 0, 64);
    EXPECT_EQ(qtop, 0);
    EXPECT_LE(qbottom, 13);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (x >= 32 || y >= 32) {
                ASSERT_EQ(quarter.pixel(x, y)[0], 0) << x << "," << y;
            }
}

TEST_P(Render, EveryMethodShowsTheKeysAtZeroAndOne) {
    for (const auto& [from, to] : std::vector<std::pair<const char*, const char*>>{
             {"fixed:xyz:0,90,0", "fixed:xyz:90,45,90"},
             {"axis:0,1,0:90", "axis:0,1,0:-90"},
             {"quat:1,0,0,0", "look:3,-4,5"}}) {
        for (double t : {0.0, 1.0}) {
            FrameSpec s = spec(from, to);
            s.ts = {t};
            s.overlays = [] {
                Scenario::Overlays o;  // every overlay off: the model alone
                o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts =
                    o.nose_path = o.rotation_axis = false;
                return o;
            }();
            const Image row = render(s);
            // The same frame with every viewport showing slerp, which returns
            // the key exactly.
            FrameSpec reference = s;
            reference.methods.assign(5, Method::Slerp);
            const Image keys = render(reference);
            EXPECT_LE(differing(row, keys, 2), 0) << from << " -> " << to << " t=" << t;
        }
    }
}

// A known camera and the library's pipeline predict where the nose marker
// lands; the pixel there is the marker's orange.
TEST_P(Render, NoseMarkerIsWhereThePipelinePredicts) {
    for (const char* key : {"quat:1,0,0,0", "axis:0,1,0:90", "fixed:xyz:-30,200,10"}) {
        FrameSpec s = spec(key, key);
        s.methods = {Method::Slerp};
        s.layout = Layout::Single;
        s.width = 400;
        s.height = 300;
        s.overlays = [] {
            Scenario::Overlays o;  // every overlay off: the model alone
            o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts = o.nose_path =
                o.rotation_axis = false;
            return o;
        }();
        s.observer = {{0, 0.4, 0}, {0, 0, 0}};
        // A wide angle: the nose tip is close to the eye.
        s.angle_of_view = Radians(Degrees(40));
        s.fov_axis = FovAxis::Vertical;
        // Look at the nose from in front of it, wherever the key puts it.
        const Mat3 r = s.from.matrix();
        const Vec3 nose_dir = r * Vec3{0, 0, 1};
        s.observer.eye = 3.0 * nose_dir + 0.6 * (r * Vec3{0, 1, 0});
        const Image image = render(s);
        // The marker is the cone at the tip of the nose: a point just behind
        // the tip on the axis projects inside it.
        Vec3 tip{0, 0, 0};
        for (const auto& p : model().primitives)
            for (const auto& v : p.positions)
                if (static_cast<double>(v.z) > tip.z)
                    tip = {static_cast<double>(v.x), static_cast<double>(v.y),
                           static_cast<double>(v.z)};
        const StageMatrices st = stage_matrices(s, {0, 0, s.width, s.height}, r);
        const PipelinePoint pt = run_pipeline(st, {s.width, s.height}, tip - Vec3{0, 0, 0.02});
        ASSERT_TRUE(pt.inside);
        const int x = int(pt.screen->x), y = int(pt.screen->y);
        const std::uint8_t* px = image.pixel(x, y);
        EXPECT_GT(px[0], 150) << key << " at (" << x << ", " << y << ")";
        EXPECT_GT(px[0], px[1] + 30) << key;
        EXPECT_LT(px[2], 80) << key;
    }
}

TEST_P(Render, BackFaceCullingKeepsTheClosedModelWhole) {
    // The world-to-eye transform has determinant -1 (and Vulkan's clip y is
    // negated, its front faces counter-clockwise); with the winding right,
    // culling back faces changes nothing visible on a closed model, and
    // mirroring the model (reversing its winding) shows it inside out.
    FrameSpec s = spec("fixed:xyz:20,30,0", "fixed:xyz:20,30,0");
    s.methods = {Method::Slerp};
    s.layout = Layout::Single;
    s.overlays = [] {
        Scenario::Overlays o;  // every overlay off: the model alone
        o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts = o.nose_path =
            o.rotation_axis = false;
        return o;
    }();
    const StageMatrices st = stage_matrices(s, {0, 0, s.width, s.height}, s.from.matrix());
    // Draw directly through the device with each culling choice.
    MeshUpload up;
    for (const auto& p : model().primitives) {
        const auto base = std::uint32_t(up.vertices.size());
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y,
            mv.position[2] = p.positions[v].z;
            mv.normal[0] = p.normals[v].x, mv.normal[1] = p.normals[v].y,
            mv.normal[2] = p.normals[v].z;
            up.vertices.push_back(mv);
        }
        for (auto i : p.indices)
            up.indices.push_back(base + i);
    }
    up.parts = {
        MeshPart{0, std::uint32_t(up.indices.size()), {0.8f, 0.8f, 0.8f, 1}, -1, false, false}};
    auto mesh = device().create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    DrawState cull, no_cull;
    no_cull.cull_back_faces = false;
    const Image culled = draw_one(*mesh, draw_uniforms(st, s), cull, s.width, s.height);
    const Image all = draw_one(*mesh, draw_uniforms(st, s), no_cull, s.width, s.height);
    int covered = 0;
    for (std::size_t i = 0; i < culled.rgba.size(); i += 4)
        covered += culled.rgba[i] > 0;
    EXPECT_GT(covered, 2000);
    // Equal up to the odd pixel where coplanar faces meet.
    EXPECT_LE(differing(culled, all), covered / 200);
    // With the winding reversed (mirror the model), back-face culling removes
    // the faces toward the observer: the picture changes.
    StageMatrices mirrored = st;
    Mat4 flip = Mat4::identity();
    flip(0, 0) = -1;
    mirrored.object_to_world = st.object_to_world * flip;
    const Image inside_out = draw_one(*mesh, draw_uniforms(mirrored, s), cull, s.width, s.height);
    EXPECT_GT(differing(inside_out, all), covered / 4);
}

TEST_P(Render, MultisamplingSoftensEdges) {
    auto mesh = device().create_mesh(triangle({-0.9f, -0.7f, 0, 0.8f, -0.9f, 0, 0.1f, 0.85f, 0}));
    ASSERT_TRUE(mesh.ok());
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;  // flat white: any grey pixel is partial coverage
    StageMatrices identity;
    const auto levels = [&](int samples) {
        const Image image = draw_one(*mesh, draw_uniforms(identity, s),
                                     DrawState{.depth_test = false,
                                               .depth_write = false,
                                               .cull_back_faces = false,
                                               .blend = false},
                                     200, 200, samples);
        std::set<int> seen;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4)
            seen.insert(image.rgba[i]);
        return seen.size();
    };
    EXPECT_EQ(levels(1), 2u);  // black and white only
    EXPECT_GT(levels(4), 3u);  // coverage shades along the edges
}

TEST_P(Render, DepthRunsFromZeroAtNearToOneAtFar) {
    // Eye space is the world here (identity stages but the perspective): a
    // screen-filling triangle just inside the near plane is drawn, one just
    // in front of it is clipped (z_ndc < 0), as is one just beyond far.
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    const double n = 0.5, f = 10.0;
    const auto coverage = [&](double z) {
        const float zf = float(z), k = float(3 * z);
        auto mesh = device().create_mesh(triangle({-k, -k, zf, k, -k, zf, 0, k, zf}));
        EXPECT_TRUE(mesh.ok()) << "z " << z;
        if (!mesh.ok()) return -1;
        StageMatrices st;
        st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, n, f});
        const Image image = draw_one(
            *mesh, draw_uniforms(st, s),
            DrawState{
                .depth_test = true, .depth_write = true, .cull_back_faces = false, .blend = false},
            64, 64);
        int lit = 0;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4)
            lit += image.rgba[i] > 0;
        return lit;
    };
    EXPECT_GT(coverage(1.1 * n), 1000);
    EXPECT_EQ(coverage(0.9 * n), 0);
    EXPECT_GT(coverage(0.99 * f), 1000);
    EXPECT_EQ(coverage(1.01 * f), 0);
}

TEST_P(Render, DepthTestKeepsTheNearerOfTwoTriangles) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    MeshUpload up = triangle({-3, -3, 2, 3, -3, 2, 0, 3, 2});         // near, white, drawn first
    const MeshUpload far = triangle({-6, -6, 4, 6, -6, 4, 0, 6, 4});  // far, red, drawn second
    up.vertices.insert(up.vertices.end(), far.vertices.begin(), far.vertices.end());
    up.indices = {0, 1, 2, 3, 4, 5};
    up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, true},
                MeshPart{3, 3, {1, 0, 0, 1}, -1, false, true}};
    auto mesh = device().create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    StageMatrices st;
    st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, 0.5, 10.0});
    const Image image = draw_one(*mesh, draw_uniforms(st, s), DrawState{}, 64, 64);
    const std::uint8_t* centre = image.pixel(32, 32);
    EXPECT_EQ(centre[1], 255) << "the far red triangle drew over the near white one";
    const Image no_test = draw_one(
        *mesh, draw_uniforms(st, s),
        DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false},
        64, 64);
    EXPECT_EQ(no_test.pixel(32, 32)[1], 0) << "without the depth test the last drawn wins";
}

// A part of a glTF alphaMode BLEND material is blended over what is behind
// it and writes no depth: half-transparent red over white is pink, and a far
// opaque part drawn after it still shows through where it passes the depth
// test (an opaque part there would have hidden it).
TEST_P(Render, BlendedPartsBlendAndWriteNoDepth) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    const MeshUpload near = triangle({-3, -3, 2, 3, -3, 2, 0, 3, 2});
    const MeshUpload far = triangle({-6, -6, 4, 6, -6, 4, 0, 6, 4});
    StageMatrices st;
    st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, 0.5, 10.0});
    const auto draw = [&](bool far_first, bool blend) {
        MeshUpload up = far_first ? far : near;
        const MeshUpload& second = far_first ? near : far;
        up.vertices.insert(up.vertices.end(), second.vertices.begin(), second.vertices.end());
        up.indices = {0, 1, 2, 3, 4, 5};
        MeshPart white{0, 3, {1, 1, 1, 1}, -1, false, true, false};
        MeshPart red{0, 3, {1, 0, 0, 0.5f}, -1, false, true, blend};
        (far_first ? white : red).first_index = 0;
        (far_first ? red : white).first_index = 3;
        up.parts =
            far_first ? std::vector<MeshPart>{white, red} : std::vector<MeshPart>{red, white};
        auto mesh = device().create_mesh(up);
        EXPECT_TRUE(mesh.ok());
        const Image image = draw_one(*mesh, draw_uniforms(st, s), DrawState{}, 64, 64);
        device().destroy_mesh(*mesh);
        const std::uint8_t* c = image.pixel(32, 32);
        return std::array<int, 3>{c[0], c[1], c[2]};
    };
    // Linear (1, 0.5, 0.5) is sRGB (255, 188, 188).
    const auto pink = draw(true, true);
    EXPECT_EQ(pink[0], 255);
    EXPECT_NEAR(pink[1], 188, 1);
    EXPECT_NEAR(pink[2], 188, 1);
    EXPECT_EQ(draw(true, false), (std::array<int, 3>{255, 0, 0}))
        << "an opaque part replaces what is behind";
    EXPECT_EQ(draw(false, true), (std::array<int, 3>{255, 255, 255}))
        << "the blended part wrote depth";
    EXPECT_EQ(draw(false, false), (std::array<int, 3>{255, 0, 0}))
        << "the opaque near part hides the far one";
}

TEST_P(Render, TransparentBackgroundHasZeroAlphaAroundAnOpaqueModel) {
    FrameSpec s = spec("fixed:xyz:10,20,30", "fixed:xyz:10,20,30");
    s.layout = Layout::Single;
    s.methods = {Method::Slerp};
    s.transparent = true;
    s.overlays = [] {
        Scenario::Overlays o;  // every overlay off: the model alone
        o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts = o.nose_path =
            o.rotation_axis = false;
        return o;
    }();
    const Image image = render(s);
    EXPECT_EQ(image.pixel(0, 0)[3], 0);
    EXPECT_EQ(image.pixel(s.width - 1, s.height - 1)[3], 0);
    EXPECT_EQ(image.pixel(s.width / 2, s.height / 2)[3], 255);
}

TEST_P(Render, ClearColourIsLinearAndStoredAsSrgb) {
    ASSERT_TRUE(device().begin_frame(8, 8, 4, srgb_to_linear({0.5f, 0.25f, 0.75f, 1})).ok());
    auto image = end_and_read(device());
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_NEAR(image->pixel(3, 3)[0], 128, 1);
    EXPECT_NEAR(image->pixel(3, 3)[1], 64, 1);
    EXPECT_NEAR(image->pixel(3, 3)[2], 191, 1);
}

// read_pixels is its own verb: the frame end_frame ended, as often as asked,
// until the next begin_frame (even one that fails); never during a frame.
TEST_P(Render, PixelsAreReadAfterTheFrameUntilTheNextBegins) {
    auto fresh = create_headless(GetParam());
    ASSERT_TRUE(fresh.ok()) << fresh.error().message;
    Device& d = **fresh;
    const auto refused = [&](const char* because) {
        auto image = d.read_pixels();
        ASSERT_FALSE(image.ok()) << "read_pixels " << because << " gave an image";
        EXPECT_NE(image.error().message.find(because), std::string::npos) << image.error().message;
    };
    refused("before a frame has ended");
    ASSERT_TRUE(d.begin_frame(8, 6, 4, srgb_to_linear({1, 0, 0, 1})).ok());
    refused("during a frame");
    ASSERT_TRUE(d.end_frame().ok());
    auto red = d.read_pixels();
    ASSERT_TRUE(red.ok()) << red.error().message;
    EXPECT_EQ(red->width, 8);
    EXPECT_EQ(red->height, 6);
    EXPECT_EQ(red->pixel(7, 5)[0], 255);
    EXPECT_EQ(red->pixel(7, 5)[2], 0);
    auto again = d.read_pixels();
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(again->rgba, red->rgba);
    ASSERT_FALSE(d.begin_frame(1 << 30, 8, 1, {}).ok());
    refused("before a frame has ended");
    ASSERT_TRUE(d.begin_frame(4, 4, 1, srgb_to_linear({0, 0, 1, 1})).ok());
    ASSERT_TRUE(d.end_frame().ok());
    auto blue = d.read_pixels();
    ASSERT_TRUE(blue.ok()) << blue.error().message;
    EXPECT_EQ(blue->width, 4);
    EXPECT_EQ(blue->pixel(3, 3)[2], 255);
    EXPECT_EQ(blue->pixel(3, 3)[0], 0);
}

TEST_P(Render, RenderingTwiceGivesTheSameBytes) {
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Image a = render(s), b = render(s);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST_P(Render, MatrixLerpAtItsSingularPointStaysFinite) {
    // Halfway between +90 and -90 about y the matrix flattens the aircraft
    // onto a line: nothing NaN, and the frame still draws the other methods.
    FrameSpec s = spec("axis:0,1,0:90", "axis:0,1,0:-90");
    const Image image = render(s);
    int lit = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
        lit += image.rgba[i] > 200;
    EXPECT_GT(lit, 100);
}

TEST_P(Render, AFilmstripGridDrawsEveryCell) {
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    s.layout = Layout::Grid;
    s.ts = {0, 0.25, 0.5, 0.75, 1};
    s.width = 500;
    s.height = 500;
    const Image image = render(s);
    ASSERT_EQ(image.width, 500);
    for (const scene::Cell& plan : layout_cells(s)) {
        int lit = 0;
        for (int y = plan.rect.y; y < plan.rect.y + plan.rect.height; ++y)
            for (int x = plan.rect.x; x < plan.rect.x + plan.rect.width; ++x)
                lit += image.pixel(x, y)[0] > 150;
        EXPECT_GT(lit, 50) << method_id(plan.method) << " t=" << plan.t;
    }
}

// A device between the painter and the one under test that forwards every
// verb, and can put other rectangles in set_drawn_area's place (the wrong
// area the test below gives to show that a device honours it) and keeps the
// last area it was told.
class AreaOverride final : public Device {
  public:
    explicit AreaOverride(Device& d) : d_(&d) {}
    std::function<std::vector<Rect>(const std::vector<Rect>&)> replace;
    std::vector<Rect> last_area;

    const DeviceInfo& info() const override { return d_->info(); }
    Result<MeshId> create_mesh(const MeshUpload& m) override { return d_->create_mesh(m); }
    void destroy_mesh(MeshId m) override { d_->destroy_mesh(m); }
    Result<TextureId> create_texture(const TextureDesc& t) override {
        return d_->create_texture(t);
    }
    void destroy_texture(TextureId t) override { d_->destroy_texture(t); }
    GeometryId create_geometry(Topology t) override { return d_->create_geometry(t); }
    void update_geometry(GeometryId g, const std::vector<LineVertex>& v) override {
        d_->update_geometry(g, v);
    }
    void destroy_geometry(GeometryId g) override { d_->destroy_geometry(g); }
    LiveObjects live_objects() const override { return d_->live_objects(); }
    Result<bool> begin_frame(int w, int h, int samples, Color clear) override {
        return d_->begin_frame(w, h, samples, clear);
    }
    void set_viewport(Rect r) override { d_->set_viewport(r); }
    void draw_mesh(MeshId m, const DrawUniforms& u, const DrawState& s, float opacity) override {
        d_->draw_mesh(m, u, s, opacity);
    }
    void draw_geometry(GeometryId g, const DrawUniforms& u, const DrawState& s) override {
        d_->draw_geometry(g, u, s);
    }
    void draw_ui(const UiDrawList& ui) override { d_->draw_ui(ui); }
    void set_drawn_area(const std::vector<Rect>& rects) override {
        last_area = replace ? replace(rects) : rects;
        d_->set_drawn_area(last_area);
    }
    Result<bool> end_frame() override { return d_->end_frame(); }
    Result<Image> read_pixels() override { return d_->read_pixels(); }
    Result<std::vector<std::array<float, 4>>> capture_clip_positions(
        MeshId m, const DrawUniforms& u) override {
        return d_->capture_clip_positions(m, u);
    }

  private:
    Device* d_;
};

// Plans whose draws reach in every way the drawn area must bound: a row and
// a filmstrip grid (fit framing), the eye inside the aircraft and close
// behind its tail (points at and behind the eye plane), the singular matrix
// lerp (a flattened model), wide lines, two samples, a transparent frame,
// a triangle across the eye plane, and the round-off experiment
// (frame-wide lines, no mesh).
std::vector<std::pair<std::string, scene::Plan>> drawn_area_plans(const scene::ModelRef& model) {
    std::vector<std::pair<std::string, scene::Plan>> plans;
    FrameSpec s = make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    s.framing = Scenario::ObserverSettings::Framing::Fit;
    s.model_radius = 0.87;  // the aircraft fit to the unit cube
    plans.emplace_back("row", scene::plan_frame(s, model));
    FrameSpec grid = s;
    grid.layout = Layout::Grid;
    grid.ts = {0, 0.25, 0.5, 0.75, 1};
    grid.width = grid.height = 400;
    plans.emplace_back("grid", scene::plan_frame(grid, model));
    for (const Vec3& eye : {Vec3{0, 0, 0.05}, Vec3{0, 0.1, -0.45}, Vec3{0.2, 0.05, 0.3}}) {
        FrameSpec close = s;
        close.observer.eye = eye;
        close.near = 0.01;
        close.framing = Scenario::ObserverSettings::Framing::Fixed;
        plans.emplace_back("eye at " + std::to_string(eye.x) + "," + std::to_string(eye.y) + "," +
                               std::to_string(eye.z),
                           scene::plan_frame(close, model));
    }
    FrameSpec singular = make_spec("axis:0,1,0:90", "axis:0,1,0:-90");
    plans.emplace_back("singular matrix lerp", scene::plan_frame(singular, model));
    FrameSpec wide = s;
    wide.overlays.line_width = 9.0;
    plans.emplace_back("9 px lines", scene::plan_frame(wide, model));
    FrameSpec two = s;
    two.samples = 2;
    plans.emplace_back("2 samples", scene::plan_frame(two, model));
    FrameSpec clear = s;
    clear.transparent = true;
    plans.emplace_back("transparent", scene::plan_frame(clear, model));
    // By hand: a triangle from two corners in front of the eye to one behind
    // it (clip w = z). The GPU clips it at w = 0, and what it shows runs
    // from the front corners to the viewport's top right, where the corner
    // behind projects to the bottom left: only the whole viewport bounds it.
    scene::Plan crossing;
    crossing.width = 160, crossing.height = 90, crossing.samples = 4;
    crossing.clear = {0.1f, 0.1f, 0.1f, 1};
    scene::GeometryDraw triangle;
    triangle.topology = Topology::Triangles;
    triangle.vertices = {
        {{0, 0, 2}, {1, 1, 1, 1}}, {{0.2f, 0, 2}, {1, 1, 1, 1}}, {{1, 1, -1}, {1, 1, 1, 1}}};
    triangle.uniforms.object_to_world = triangle.uniforms.world_to_eye =
        triangle.uniforms.normal_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    triangle.uniforms.eye_to_clip = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    triangle.state = DrawState{
        .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false};
    scene::ViewportPlan whole_frame;
    whole_frame.rect = {0, 0, 160, 90};
    whole_frame.draws.emplace_back(triangle);
    crossing.viewports.push_back(whole_frame);
    plans.emplace_back("a triangle across the eye plane", crossing);
    auto roundoff = load_preset("round-off", std::string(ATTITUDE_DATA_DIR) + "/scenarios");
    EXPECT_TRUE(roundoff) << roundoff.error().message;
    if (roundoff) {
        roundoff->roundoff->frames = 360;
        roundoff->image.width = 320, roundoff->image.height = 180;
        auto shot = scene::Shot::create(*roundoff, model);
        EXPECT_TRUE(shot) << shot.error().message;
        if (shot) plans.emplace_back("round-off", shot->plan(0));
    }
    return plans;
}

// The resolve limited to where the draws reached (Device::set_drawn_area,
// render/drawn_area.hpp) writes the same bytes as the resolve of the whole
// frame, for every plan above; and the area is smaller than the frame where
// it can be (else this would compare the whole resolve with itself; the
// grid's small cells are full).
TEST_P(Render, ResolvingOnlyTheDrawnAreaChangesNoPixel) {
    AreaOverride told(device());
    Painter limited(told), whole(device());
    whole.set_drawn_area_enabled(false);
    const scene::ModelRef model = scene::share_model(this->model());
    for (const auto& [name, plan] : drawn_area_plans(model)) {
        auto a = limited.draw_image(plan);
        auto b = whole.draw_image(plan);
        ASSERT_TRUE(a.ok() && b.ok()) << name;
        EXPECT_EQ(differing(*a, *b), 0)
            << name << ": largest difference " << max_difference(*a, *b);
        std::int64_t covered = 0;
        for (const Rect& r : told.last_area)
            covered += std::int64_t{r.width} * r.height;
        if (name == "row" || name == "2 samples" || name == "transparent") {
            EXPECT_LT(covered, std::int64_t{plan.width} * plan.height * 3 / 4)
                << name << ": the area is not smaller";
        }
    }
}

// The sibling that proves the comparison above can fail: told a smaller
// area than the draws reached, a device resolves only there. Inside it the
// pixels are the whole resolve's, outside every one is the clear colour,
// and so the image differs from the whole resolve.
TEST_P(Render, ADeviceResolvesOnlyTheDrawnAreaItIsTold) {
    const scene::ModelRef model = scene::share_model(this->model());
    const scene::Plan plan =
        scene::plan_frame(make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90"), model);
    Painter whole(device());
    whole.set_drawn_area_enabled(false);
    auto full = whole.draw_image(plan);
    ASSERT_TRUE(full.ok()) << full.error().message;
    AreaOverride told(device());
    // Each rectangle's left half only.
    told.replace = [](const std::vector<Rect>& rects) {
        std::vector<Rect> halves;
        for (Rect r : rects)
            halves.push_back({r.x, r.y, r.width / 2, r.height});
        return halves;
    };
    Painter painter(told);
    auto cut = painter.draw_image(plan);
    ASSERT_TRUE(cut.ok()) << cut.error().message;
    ASSERT_FALSE(told.last_area.empty());
    const auto in_area = [&](int x, int y) {
        for (const Rect& r : told.last_area)
            if (x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height) return true;
        return false;
    };
    // The labels are drawn after the resolve, over any pixel: compare below them.
    const int below_labels = plan.height / 3;
    int inside = 0, outside_not_clear = 0, inside_wrong = 0;
    const std::uint8_t* clear = full->pixel(0, plan.height - 1);
    for (int y = below_labels; y < plan.height; ++y)
        for (int x = 0; x < plan.width; ++x) {
            const std::uint8_t* got = cut->pixel(x, y);
            if (in_area(x, y)) {
                ++inside;
                inside_wrong += std::memcmp(got, full->pixel(x, y), 4) != 0;
            } else {
                outside_not_clear += std::memcmp(got, clear, 4) != 0;
            }
        }
    EXPECT_GT(inside, 1000);
    EXPECT_EQ(inside_wrong, 0);
    EXPECT_EQ(outside_not_clear, 0);
    EXPECT_GT(differing(*full, *cut), 500) << "the cut area's image is the whole resolve's";
}

// A model replaced by another leaves the device: the painter frees the old
// one's mesh and textures at the next draw (the viewer opening model after
// model), so fifty switches leave the device holding what one model did,
// and the painter's end leaves what was there before it, on both backends.
TEST_P(Render, SwitchingModelsFiftyTimesLeavesTheLiveObjectsWhereTheyStarted) {
    model::LoadOptions o;
    o.placement = ModelPlacement::Fit;
    auto textured = model::load_gltf(std::string(ATTITUDE_TEXTURED_MODEL), o);
    ASSERT_TRUE(textured.ok()) << textured.error().message;
    ASSERT_FALSE(textured->textures.empty());
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Image expected = render(s);  // the suite's own painter: its objects count in `before`
    const LiveObjects before = device().live_objects();
    {
        Painter painter(device());
        scene::ModelRef current = scene::share_model(model());
        ASSERT_TRUE(painter.draw(scene::plan_frame(s, current)).ok());
        const LiveObjects one_model = device().live_objects();
        EXPECT_EQ(one_model.meshes, before.meshes + 1);
        for (int i = 0; i < 50; ++i) {
            current = scene::share_model(i % 2 ? model() : *textured);
            auto image = painter.draw_image(scene::plan_frame(s, current));
            ASSERT_TRUE(image.ok()) << image.error().message;
            if (i % 2) {
                EXPECT_EQ(device().live_objects(), one_model) << "after switch " << i;
            } else {
                EXPECT_EQ(device().live_objects().textures,
                          one_model.textures + textured->textures.size());
            }
        }
        // The last frame drew the aircraft after a textured model: what it
        // drew still comes out right.
        const Image after = painter.draw_image(scene::plan_frame(s, current)).value();
        EXPECT_EQ(after.rgba, expected.rgba);
    }
    EXPECT_EQ(device().live_objects(), before);
}

// Backends/Render.<check>/gl and /vulkan: the suffix is backend_id's, which
// tests/render/CMakeLists.txt's filters and labels go by.
std::string backend_name(const ::testing::TestParamInfo<Backend>& param) {
    return std::string(backend_id(param.param));
}
INSTANTIATE_TEST_SUITE_P(Backends, Render, ::testing::ValuesIn(kBackends), backend_name);

}  // namespace
}  // namespace attitude::render
