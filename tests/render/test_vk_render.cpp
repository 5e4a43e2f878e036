// Headless Vulkan on Mesa (lavapipe): the same ground as test_gl_render.cpp
// (the GPU runs the library's pipeline, the frame shows the keys where they
// belong, winding, depth, MSAA, transparency, determinism), plus a run under
// the validation layer and agreement with the OpenGL backend. ctest label
// "vulkan".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

#include "core/orientation_spec.hpp"
#include "model/gltf_loader.hpp"
#include "frame_painter.hpp"

namespace attitude::render {
namespace {

model::Model load_aircraft() {
    model::LoadOptions o;
    o.placement = model::Placement::FitUnitCube;
    auto m = model::load_gltf(ATTITUDE_AIRCRAFT, o);
    EXPECT_TRUE(m.ok()) << m.error().message;
    return m.ok() ? std::move(m).value() : model::Model{};
}

FrameSpec make_spec(const char* from, const char* to) {
    FrameSpec s;
    s.from = *parse_orientation_spec(from);
    s.to = *parse_orientation_spec(to);
    s.methods.assign(kFiveMethods.begin(), kFiveMethods.end());
    s.width = 320;
    s.height = 180;
    return s;
}

int differing(const Image& a, const Image& b, int threshold = 0) {
    int n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); i += 4)
        for (int c = 0; c < 4; ++c)
            if (std::abs(int(a.rgba[i + std::size_t(c)]) - int(b.rgba[i + std::size_t(c)])) > threshold) {
                ++n;
                break;
            }
    return n;
}

int max_difference(const Image& a, const Image& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

MeshUpload triangle(std::array<float, 9> xyz, bool double_sided = true) {
    MeshUpload up;
    for (int v = 0; v < 3; ++v)
        up.vertices.push_back({{xyz[std::size_t(3 * v)], xyz[std::size_t(3 * v + 1)], xyz[std::size_t(3 * v + 2)]},
                               {0, 0, -1}, {1, 1, 1, 1}, {0, 0}});
    up.indices = {0, 1, 2};
    up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, double_sided}};
    return up;
}

class Vk : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto d = create_vulkan_headless();
        ASSERT_TRUE(d.ok()) << d.error().message;
        device_ = std::move(d).value().release();
        model_ = new model::Model(load_aircraft());
        auto f = FramePainter::create(*device_, *model_);
        ASSERT_TRUE(f.ok()) << f.error().message;
        frame_ = new FramePainter(std::move(f).value());
    }
    static void TearDownTestSuite() {
        // Debug builds run every test here under the validation layer.
        if (device_)
            for (const auto& m : vulkan_validation_messages(*device_)) ADD_FAILURE() << m;
        delete frame_;
        delete model_;
        delete device_;
    }
    static FrameSpec spec(const char* from, const char* to) { return make_spec(from, to); }
    static Image render(const FrameSpec& s) {
        auto image = frame_->render(s);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
    static Image draw_one(MeshId mesh, const DrawUniforms& u, const DrawState& state, int w, int h, int samples = 1,
                          Rect viewport = {}) {
        EXPECT_TRUE(device_->begin_frame(w, h, samples, {0, 0, 0, 1}).ok());
        device_->set_viewport(viewport.width ? viewport : Rect{0, 0, w, h});
        device_->draw_mesh(mesh, u, state);
        auto image = device_->end_frame();
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
    static inline Device* device_ = nullptr;
    static inline model::Model* model_ = nullptr;
    static inline FramePainter* frame_ = nullptr;
};

TEST_F(Vk, DeviceIsLavapipe) {
    const DeviceInfo& i = device_->info();
    EXPECT_EQ(i.api, "Vulkan");
    EXPECT_NE(i.renderer.find("llvmpipe"), std::string::npos) << i.renderer;
    std::cout << "renderer: " << i.renderer << " | " << i.version << " | " << i.context << "\n";
}

TEST(VkCreate, AnUnknownDeviceNameListsTheDevices) {
    auto d = create_vulkan_headless({"no-such-gpu", false});
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("no-such-gpu"), std::string::npos) << d.error().message;
    EXPECT_NE(d.error().message.find("llvmpipe"), std::string::npos) << d.error().message;
}

TEST(VkCreate, ADeviceIsChosenByAnySubstringOfItsName) {
    auto d = create_vulkan_headless({"LLVMPIPE", false});
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_NE((*d)->info().renderer.find("llvmpipe"), std::string::npos);
}

// The libraries of this process whose file name contains `part`
// (/proc/self/maps), e.g. other Vulkan drivers than lavapipe.
std::set<std::string> mapped_libraries(const std::string& part) {
    std::set<std::string> found;
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) {
        const auto slash = line.rfind('/');
        if (slash != std::string::npos && line.find(part, slash) != std::string::npos) found.insert(line.substr(slash + 1));
    }
    return found;
}

// The default headless device is lavapipe, found with the loader pointed at
// lavapipe's manifest alone: no other driver is opened, and the variable that
// did it is gone again afterwards. A user's own driver variable is obeyed.
TEST(VkCreate, TheDefaultDeviceOpensNoOtherDriverAndLeavesTheEnvironmentAlone) {
    if (std::getenv("VK_DRIVER_FILES") || std::getenv("VK_ICD_FILENAMES") || std::getenv("VK_ADD_DRIVER_FILES"))
        GTEST_SKIP() << "the environment names Vulkan drivers already";
    auto d = create_vulkan_headless();
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_NE((*d)->info().renderer.find("llvmpipe"), std::string::npos);
    EXPECT_EQ(std::getenv("VK_DRIVER_FILES"), nullptr);
    std::set<std::string> drivers = mapped_libraries("libvulkan_");
    drivers.erase("libvulkan_lvp.so");
    EXPECT_TRUE(drivers.empty()) << "other drivers were opened: " << *drivers.begin();
}

TEST(VkCreate, AUsersDriverVariableIsObeyed) {
    if (std::getenv("VK_DRIVER_FILES")) GTEST_SKIP() << "VK_DRIVER_FILES is set already";
    setenv("VK_DRIVER_FILES", "/nonexistent/no_icd.json", 1);
    auto d = create_vulkan_headless();
    unsetenv("VK_DRIVER_FILES");
    ASSERT_FALSE(d.ok()) << "a device was made although VK_DRIVER_FILES names no driver";
    EXPECT_NE(d.error().message.find("VK_DRIVER_FILES=/nonexistent/no_icd.json"), std::string::npos) << d.error().message;
}

// The vertex shader's clip-space output, written to a storage buffer by
// shaders/capture.vert, equals the library's double-precision chain to float
// precision. Vulkan's draws run with flags.z = -1 (the one place the y
// direction is handled), so the GPU's clip y is the library's negated.
TEST_F(Vk, VertexShaderRunsTheLibrarysPipeline) {
    MeshUpload up;
    for (const auto& p : model_->primitives)
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y, mv.position[2] = p.positions[v].z;
            mv.normal[1] = 1;
            up.vertices.push_back(mv);
        }
    up.indices = {0, 1, 2};
    up.parts = {MeshPart{}};
    auto mesh = device_->create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Rect vp{0, 0, 640, 360};
    for (Method m : kAllMethods) {
        for (double t : {0.0, 0.37, 1.0}) {
            const Mat3 r = interpolate(m, s.from, s.to, t, s.options).matrix;
            const StageMatrices st = stage_matrices(s, vp, r);
            auto clip = device_->capture_clip_positions(*mesh, draw_uniforms(st, s));
            ASSERT_TRUE(clip.ok()) << clip.error().message;
            ASSERT_EQ(clip->size(), up.vertices.size());
            double worst = 0;
            for (std::size_t v = 0; v < up.vertices.size(); ++v) {
                const MeshVertex& mv = up.vertices[v];
                const PipelinePoint cpu = run_pipeline(st, {640, 360}, {static_cast<double>(mv.position[0]), static_cast<double>(mv.position[1]), static_cast<double>(mv.position[2])});
                const auto& g = (*clip)[v];
                const double scale = std::max(1.0, std::fabs(cpu.clip.w));
                const double expected[4] = {cpu.clip.x, -cpu.clip.y, cpu.clip.z, cpu.clip.w};
                for (int k = 0; k < 4; ++k) worst = std::max(worst, std::fabs(double(g[std::size_t(k)]) - expected[k]) / scale);
            }
            EXPECT_LT(worst, 2e-6) << method_id(m) << " t=" << t;
        }
    }
}

// NDC y up is the image's top, and a viewport rect (top-left origin) lands
// where it says: the y convention end to end.
TEST_F(Vk, NdcUpIsTheTopOfTheImageAndViewportsAreTopLeftBased) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    StageMatrices identity;
    // Everything above y_ndc = 0.2, across the whole width.
    auto upper = device_->create_mesh(triangle({-3, 0.2f, 0.5f, 3, 0.2f, 0.5f, 0, 3, 0.5f}));
    ASSERT_TRUE(upper.ok());
    const auto lit_rows = [](const Image& im, int x0, int x1) {
        int top = im.height, bottom = -1;
        for (int y = 0; y < im.height; ++y)
            for (int x = x0; x < x1; ++x)
                if (im.pixel(x, y)[0] > 0) top = std::min(top, y), bottom = std::max(bottom, y);
        return std::pair{top, bottom};
    };
    const Image whole = draw_one(*upper, draw_uniforms(identity, s), DrawState{false, false, false, false}, 64, 64);
    const auto [top, bottom] = lit_rows(whole, 0, 64);
    EXPECT_EQ(top, 0);
    EXPECT_LE(bottom, 26);  // y_ndc >= 0.2 is y_s <= 25.6
    // The same triangle in the top-left quarter of a 64x64 frame.
    const Image quarter = draw_one(*upper, draw_uniforms(identity, s), DrawState{false, false, false, false}, 64, 64, 1, {0, 0, 32, 32});
    const auto [qtop, qbottom] = lit_rows(quarter, 0, 64);
    EXPECT_EQ(qtop, 0);
    EXPECT_LE(qbottom, 13);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (x >= 32 || y >= 32) {
                ASSERT_EQ(quarter.pixel(x, y)[0], 0) << x << "," << y;
            }
}

TEST_F(Vk, EveryMethodShowsTheKeysAtZeroAndOne) {
    for (const auto& [from, to] : std::vector<std::pair<const char*, const char*>>{
             {"fixed:xyz:0,90,0", "fixed:xyz:90,45,90"}, {"axis:0,1,0:90", "axis:0,1,0:-90"}, {"quat:1,0,0,0", "look:3,-4,5"}}) {
        for (double t : {0.0, 1.0}) {
            FrameSpec s = spec(from, to);
            s.ts = {t};
            s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
            const Image row = render(s);
            FrameSpec reference = s;
            reference.methods.assign(5, Method::Slerp);
            const Image keys = render(reference);
            EXPECT_LE(differing(row, keys, 2), 0) << from << " -> " << to << " t=" << t;
        }
    }
}

TEST_F(Vk, NoseMarkerIsWhereThePipelinePredicts) {
    for (const char* key : {"quat:1,0,0,0", "axis:0,1,0:90", "fixed:xyz:-30,200,10"}) {
        FrameSpec s = spec(key, key);
        s.methods = {Method::Slerp};
        s.layout = Layout::Single;
        s.width = 400;
        s.height = 300;
        s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
        const Mat3 r = s.from.matrix();
        const Vec3 nose_dir = r * Vec3{0, 0, 1};
        s.observer = {{0, 0.4, 0}, {0, 0, 0}};
        // A wide angle: the nose tip is close to the eye.
        s.angle_of_view = Radians(Degrees(40));
        s.fov_axis = FovAxis::Vertical;
        s.observer.eye = 3.0 * nose_dir + 0.6 * (r * Vec3{0, 1, 0});
        const Image image = render(s);
        Vec3 tip{0, 0, 0};
        for (const auto& p : model_->primitives)
            for (const auto& v : p.positions) if (static_cast<double>(v.z) > tip.z) tip = {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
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

TEST_F(Vk, BackFaceCullingKeepsTheClosedModelWhole) {
    // The world-to-eye transform has determinant -1 and Vulkan's clip y is
    // negated; with VK_FRONT_FACE_COUNTER_CLOCKWISE right, culling back faces
    // changes nothing visible on a closed model, and mirroring the model
    // (reversing its winding) shows it inside out.
    FrameSpec s = spec("fixed:xyz:20,30,0", "fixed:xyz:20,30,0");
    const StageMatrices st = stage_matrices(s, {0, 0, s.width, s.height}, s.from.matrix());
    MeshUpload up;
    for (const auto& p : model_->primitives) {
        const auto base = std::uint32_t(up.vertices.size());
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y, mv.position[2] = p.positions[v].z;
            mv.normal[0] = p.normals[v].x, mv.normal[1] = p.normals[v].y, mv.normal[2] = p.normals[v].z;
            up.vertices.push_back(mv);
        }
        for (auto i : p.indices) up.indices.push_back(base + i);
    }
    up.parts = {MeshPart{0, std::uint32_t(up.indices.size()), {0.8f, 0.8f, 0.8f, 1}, -1, false, false}};
    auto mesh = device_->create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    DrawState cull, no_cull;
    no_cull.cull_back_faces = false;
    const Image culled = draw_one(*mesh, draw_uniforms(st, s), cull, s.width, s.height);
    const Image all = draw_one(*mesh, draw_uniforms(st, s), no_cull, s.width, s.height);
    int covered = 0;
    for (std::size_t i = 0; i < culled.rgba.size(); i += 4) covered += culled.rgba[i] > 0;
    EXPECT_GT(covered, 2000);
    EXPECT_LE(differing(culled, all), covered / 200);
    StageMatrices mirrored = st;
    Mat4 flip = Mat4::identity();
    flip(0, 0) = -1;
    mirrored.object_to_world = st.object_to_world * flip;
    const Image inside_out = draw_one(*mesh, draw_uniforms(mirrored, s), cull, s.width, s.height);
    EXPECT_GT(differing(inside_out, all), covered / 4);
}

TEST_F(Vk, MultisamplingSoftensEdges) {
    auto mesh = device_->create_mesh(triangle({-0.9f, -0.7f, 0, 0.8f, -0.9f, 0, 0.1f, 0.85f, 0}));
    ASSERT_TRUE(mesh.ok());
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;  // flat white: any grey pixel is partial coverage
    StageMatrices identity;
    const auto levels = [&](int samples) {
        const Image image = draw_one(*mesh, draw_uniforms(identity, s), DrawState{false, false, false, false}, 200, 200, samples);
        std::set<int> seen;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) seen.insert(image.rgba[i]);
        return seen.size();
    };
    EXPECT_EQ(levels(1), 2u);  // black and white only
    EXPECT_GT(levels(4), 3u);  // coverage shades along the edges
}

TEST_F(Vk, DepthRunsFromZeroAtNearToOneAtFar) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    const double n = 0.5, f = 10.0;
    const auto coverage = [&](double z) {
        const float zf = float(z), k = float(3 * z);
        auto mesh = device_->create_mesh(triangle({-k, -k, zf, k, -k, zf, 0, k, zf}));
        StageMatrices st;
        st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, n, f});
        const Image image = draw_one(*mesh, draw_uniforms(st, s), DrawState{true, true, false, false}, 64, 64);
        int lit = 0;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] > 0;
        return lit;
    };
    EXPECT_GT(coverage(1.1 * n), 1000);
    EXPECT_EQ(coverage(0.9 * n), 0);
    EXPECT_GT(coverage(0.99 * f), 1000);
    EXPECT_EQ(coverage(1.01 * f), 0);
}

TEST_F(Vk, DepthTestKeepsTheNearerOfTwoTriangles) {
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    MeshUpload up = triangle({-3, -3, 2, 3, -3, 2, 0, 3, 2});         // near, white, drawn first
    const MeshUpload far = triangle({-6, -6, 4, 6, -6, 4, 0, 6, 4});  // far, red, drawn second
    up.vertices.insert(up.vertices.end(), far.vertices.begin(), far.vertices.end());
    up.indices = {0, 1, 2, 3, 4, 5};
    up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, true}, MeshPart{3, 3, {1, 0, 0, 1}, -1, false, true}};
    auto mesh = device_->create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    StageMatrices st;
    st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, 0.5, 10.0});
    const Image image = draw_one(*mesh, draw_uniforms(st, s), DrawState{}, 64, 64);
    const std::uint8_t* centre = image.pixel(32, 32);
    EXPECT_EQ(centre[1], 255) << "the far red triangle drew over the near white one";
    const Image no_test = draw_one(*mesh, draw_uniforms(st, s), DrawState{false, false, false, false}, 64, 64);
    EXPECT_EQ(no_test.pixel(32, 32)[1], 0) << "without the depth test the last drawn wins";
}

TEST_F(Vk, TransparentBackgroundHasZeroAlphaAroundAnOpaqueModel) {
    FrameSpec s = spec("fixed:xyz:10,20,30", "fixed:xyz:10,20,30");
    s.layout = Layout::Single;
    s.methods = {Method::Slerp};
    s.transparent = true;
    s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
    const Image image = render(s);
    EXPECT_EQ(image.pixel(0, 0)[3], 0);
    EXPECT_EQ(image.pixel(s.width - 1, s.height - 1)[3], 0);
    EXPECT_EQ(image.pixel(s.width / 2, s.height / 2)[3], 255);
}

TEST_F(Vk, ClearColourIsLinearAndStoredAsSrgb) {
    ASSERT_TRUE(device_->begin_frame(8, 8, 4, srgb_to_linear({0.5f, 0.25f, 0.75f, 1})).ok());
    auto image = device_->end_frame();
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_NEAR(image->pixel(3, 3)[0], 128, 1);
    EXPECT_NEAR(image->pixel(3, 3)[1], 64, 1);
    EXPECT_NEAR(image->pixel(3, 3)[2], 191, 1);
}

TEST_F(Vk, RenderingTwiceGivesTheSameBytes) {
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Image a = render(s), b = render(s);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST_F(Vk, MatrixLerpAtItsSingularPointStaysFinite) {
    FrameSpec s = spec("axis:0,1,0:90", "axis:0,1,0:-90");
    const Image image = render(s);
    int lit = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] > 200;
    EXPECT_GT(lit, 100);
}

TEST_F(Vk, AFilmstripGridDrawsEveryCell) {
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
            for (int x = plan.rect.x; x < plan.rect.x + plan.rect.width; ++x) lit += image.pixel(x, y)[0] > 150;
        EXPECT_GT(lit, 50) << method_id(plan.method) << " t=" << plan.t;
    }
}

// A 2x2 sRGB texture, nearest and clamped, on a screen-filling quad: the
// texels come back as they went in (sRGB decode on sampling, encode on store).
MeshUpload textured_quad(TextureId texture) {
    MeshUpload up;
    up.vertices = {{{-1, -1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 1}},
                   {{1, -1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {1, 1}},
                   {{1, 1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {1, 0}},
                   {{-1, 1, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}}};
    up.indices = {0, 1, 2, 0, 2, 3};
    up.parts = {MeshPart{0, 6, {1, 1, 1, 1}, texture, false, true}};
    return up;
}
constexpr std::uint8_t kTexels[16] = {200, 30, 30, 255, 30, 200, 30, 255, 30, 30, 200, 255, 240, 240, 240, 255};

Image draw_textured(Device& d, bool nearest) {
    auto tex = d.create_texture({2, 2, kTexels, Wrap::ClampToEdge, Wrap::ClampToEdge, nearest});
    EXPECT_TRUE(tex.ok()) << tex.error().message;
    auto mesh = d.create_mesh(textured_quad(*tex));
    EXPECT_TRUE(mesh.ok());
    FrameSpec s = make_spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    EXPECT_TRUE(d.begin_frame(64, 64, 1, {0, 0, 0, 1}).ok());
    d.set_viewport({0, 0, 64, 64});
    d.draw_mesh(*mesh, draw_uniforms(StageMatrices{}, s), DrawState{false, false, false, false});
    auto image = d.end_frame();
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image.ok() ? std::move(image).value() : Image{};
}

TEST_F(Vk, TexturesAreSrgbAndTexcoordZeroIsTheTopRow) {
    const Image image = draw_textured(*device_, true);
    const auto expect_texel = [&](int x, int y, int texel) {
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(image.pixel(x, y)[c], kTexels[4 * texel + c], 1) << x << "," << y << " channel " << c;
    };
    expect_texel(16, 16, 0);  // texcoord (0, 0) at the top left, as glTF has it
    expect_texel(48, 16, 1);
    expect_texel(16, 48, 2);
    expect_texel(48, 48, 3);
    const Image smooth = draw_textured(*device_, false);
    EXPECT_GT(differing(image, smooth, 8), 100) << "linear filtering blends the texels";
}

// Every Vulkan call of a frame with every feature in it (MSAA and not, all
// pipeline variants the frame uses, overlays, text, textures, the capture)
// under VK_LAYER_KHRONOS_validation: no message at all.
TEST(VkValidation, AFullFrameReportsNothing) {
    auto d = create_vulkan_headless({"", true});
    ASSERT_TRUE(d.ok()) << d.error().message;
    Device& device = **d;
    EXPECT_NE(device.info().context.find("validation"), std::string::npos) << device.info().context;
    const model::Model model = load_aircraft();
    auto f = FramePainter::create(device, model);
    ASSERT_TRUE(f.ok()) << f.error().message;
    FrameSpec s = make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    s.overlays.ground_grid = true;
    for (int samples : {4, 1}) {
        s.samples = samples;
        auto image = f->render(s);
        ASSERT_TRUE(image.ok()) << image.error().message;
    }
    s.layout = Layout::Grid;
    s.ts = {0, 0.5, 1};
    s.transparent = true;
    ASSERT_TRUE(f->render(s).ok());
    draw_textured(device, false);
    draw_textured(device, true);
    auto mesh = device.create_mesh(triangle({0, 0, 1, 1, 0, 1, 0, 1, 1}));
    ASSERT_TRUE(mesh.ok());
    auto clip = device.capture_clip_positions(*mesh, draw_uniforms(StageMatrices{}, s));
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    const auto messages = vulkan_validation_messages(device);
    for (const auto& m : messages) ADD_FAILURE() << m;
    EXPECT_TRUE(messages.empty());
}

// The two backends draw the same frame from the same matrices: same GLSL,
// same matrices, same llvmpipe rasteriser behind both on Mesa.
//
// Measured on Mesa 22.3.6 (llvmpipe/lavapipe, LLVM 15), 320x180, gimbal-lock
// keys, five methods, labels and overlays on, 4 samples: max channel
// difference 148, 1513 pixels (2.6%) differ by more than 8, mean per-pixel
// max-channel difference 0.88, and pixels away from edges (3x3 flat within 2
// in both images) differ by at most 0 (1 at 640x360 and 1600x900). With one
// sample and no line overlays the two are bit-identical. The differences are
// at edges only and have two causes:
//   - MSAA: llvmpipe has one 4x sample pattern in memory coordinates; GL
//     stores the image bottom row first, Vulkan top row first, so relative
//     to the picture GL's pattern is the vertical mirror of Vulkan's and an
//     edge pixel can cover one sample more or less (one sample of a full
//     contrast edge is 1/4 linear, about 137 of 255 in sRGB). Rendering
//     Vulkan upside down and flipping the read-back (not what the SPEC's one
//     y convention wants) makes 4x MSAA frames agree to within 10.
//   - lines: GL's and Vulkan's line rasterisation rules differ; a 1-pixel
//     line can land one pixel over (up to 230 at 1 sample).
// So the maximum difference is not a useful bound; the tolerances are:
// edge-free pixels within 2, pixels off by more than 8 at most 4% (measured
// 2.6%), mean difference at most 1.5 (measured 0.88).
TEST(VkAgainstGl, TheSameFrameOnBothBackends) {
    auto gl = create_gl_headless();
    if (!gl.ok()) GTEST_SKIP() << "no OpenGL to compare with: " << gl.error().message;
    auto vk = create_vulkan_headless();
    ASSERT_TRUE(vk.ok()) << vk.error().message;
    const model::Model model = load_aircraft();
    auto gl_frames = FramePainter::create(**gl, model);
    auto vk_frames = FramePainter::create(**vk, model);
    ASSERT_TRUE(gl_frames.ok() && vk_frames.ok());
    FrameSpec s = make_spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");  // labels and overlays on, 4 samples
    ASSERT_EQ(s.samples, 4);
    auto a = gl_frames->render(s);
    auto b = vk_frames->render(s);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->rgba.size(), b->rgba.size());

    const auto flat = [](const Image& im, int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int xx = std::clamp(x + dx, 0, im.width - 1), yy = std::clamp(y + dy, 0, im.height - 1);
                for (int c = 0; c < 4; ++c)
                    if (std::abs(int(im.pixel(xx, yy)[c]) - int(im.pixel(x, y)[c])) > 2) return false;
            }
        return true;
    };
    int worst = 0, over8 = 0, flat_worst = 0;
    double sum = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            int d = 0;
            for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a->pixel(x, y)[c]) - int(b->pixel(x, y)[c])));
            worst = std::max(worst, d);
            over8 += d > 8;
            sum += d;
            if (flat(*a, x, y) && flat(*b, x, y)) flat_worst = std::max(flat_worst, d);
        }
    const double pixels = double(s.width) * s.height;
    std::cout << "GL vs Vulkan, 320x180 gimbal lock, 4 samples: max channel difference " << worst
              << ", pixels differing by more than 8: " << over8 << " (" << 100 * over8 / pixels << "%), mean "
              << sum / pixels << ", away from edges at most " << flat_worst << "\n";
    EXPECT_LE(flat_worst, 2);
    EXPECT_LE(over8 / pixels, 0.04);
    EXPECT_LE(sum / pixels, 1.5);

    // One sample, no lines (labels, ghosts, the model): the same bytes.
    s.samples = 1;
    s.overlays = Scenario::Overlays{true, false, false, false, true, false, false};
    auto a1 = gl_frames->render(s);
    auto b1 = vk_frames->render(s);
    ASSERT_TRUE(a1.ok() && b1.ok());
    EXPECT_EQ(differing(*a1, *b1), 0) << "max difference " << max_difference(*a1, *b1);
}

}  // namespace
}  // namespace attitude::render
