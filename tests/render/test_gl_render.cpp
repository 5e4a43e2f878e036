// Headless OpenGL on Mesa (llvmpipe): the GPU runs the library's pipeline, the
// frame shows the keys where they belong, and the conventions hold (winding,
// depth, MSAA, transparency, determinism). ctest label "gl".
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/orientation_spec.hpp"
#include "model/gltf_loader.hpp"
#include "frame_painter.hpp"

namespace attitude::render {
namespace {

class Gl : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto d = create_gl_headless();
        ASSERT_TRUE(d.ok()) << d.error().message;
        device_ = std::move(d).value().release();
        model::LoadOptions o;
        o.placement = model::Placement::FitUnitCube;
        auto m = model::load_gltf(ATTITUDE_AIRCRAFT, o);
        ASSERT_TRUE(m.ok()) << m.error().message;
        model_ = new model::Model(std::move(m).value());
        auto f = FramePainter::create(*device_, *model_);
        ASSERT_TRUE(f.ok()) << f.error().message;
        frame_ = new FramePainter(std::move(f).value());
    }
    static void TearDownTestSuite() {
        delete frame_;
        delete model_;
        delete device_;
    }
    static FrameSpec spec(const char* from, const char* to) {
        FrameSpec s;
        s.from = *parse_orientation_spec(from);
        s.to = *parse_orientation_spec(to);
        s.methods.assign(kFiveMethods.begin(), kFiveMethods.end());
        s.width = 320;
        s.height = 180;
        return s;
    }
    static Image render(const FrameSpec& s) {
        auto image = frame_->render(s);
        EXPECT_TRUE(image.ok()) << image.error().message;
        return image.ok() ? std::move(image).value() : Image{};
    }
    static int differing(const Image& a, const Image& b, int threshold = 0) {
        int n = 0;
        for (std::size_t i = 0; i < a.rgba.size(); i += 4)
            for (int c = 0; c < 4; ++c)
                if (std::abs(int(a.rgba[i + std::size_t(c)]) - int(b.rgba[i + std::size_t(c)])) > threshold) {
                    ++n;
                    break;
                }
        return n;
    }
    static inline Device* device_ = nullptr;
    static inline model::Model* model_ = nullptr;
    static inline FramePainter* frame_ = nullptr;
};

TEST_F(Gl, ContextIsOpenGL45OnMesa) {
    const DeviceInfo& i = device_->info();
    EXPECT_EQ(i.api, "OpenGL");
    EXPECT_NE(i.version.find("4.5"), std::string::npos) << i.version;
    std::cout << "renderer: " << i.renderer << " | " << i.version << " | " << i.context << "\n";
}

// The vertex shader's clip-space output, read back by transform feedback,
// equals the library's double-precision chain to float precision.
TEST_F(Gl, VertexShaderRunsTheLibrarysPipeline) {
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
                for (int k = 0; k < 4; ++k) worst = std::max(worst, std::fabs(double(g[std::size_t(k)]) - cpu.clip[k]) / scale);
            }
            EXPECT_LT(worst, 2e-6) << method_id(m) << " t=" << t;
        }
    }
}

TEST_F(Gl, EveryMethodShowsTheKeysAtZeroAndOne) {
    for (const auto& [from, to] : std::vector<std::pair<const char*, const char*>>{
             {"fixed:xyz:0,90,0", "fixed:xyz:90,45,90"}, {"axis:0,1,0:90", "axis:0,1,0:-90"}, {"quat:1,0,0,0", "look:3,-4,5"}}) {
        for (double t : {0.0, 1.0}) {
            FrameSpec s = spec(from, to);
            s.ts = {t};
            s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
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
TEST_F(Gl, NoseMarkerIsWhereThePipelinePredicts) {
    for (const char* key : {"quat:1,0,0,0", "axis:0,1,0:90", "fixed:xyz:-30,200,10"}) {
        FrameSpec s = spec(key, key);
        s.methods = {Method::Slerp};
        s.layout = Layout::Single;
        s.width = 400;
        s.height = 300;
        s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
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

TEST_F(Gl, BackFaceCullingKeepsTheClosedModelWhole) {
    // The world-to-eye transform has determinant -1; with the winding right,
    // culling back faces changes nothing visible on a closed model, and
    // culling the front faces shows it inside out.
    FrameSpec s = spec("fixed:xyz:20,30,0", "fixed:xyz:20,30,0");
    s.methods = {Method::Slerp};
    s.layout = Layout::Single;
    s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
    const StageMatrices st = stage_matrices(s, {0, 0, s.width, s.height}, s.from.matrix());
    // Draw directly through the device with each culling choice.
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
    const auto draw = [&](bool cull) {
        EXPECT_TRUE(device_->begin_frame(s.width, s.height, 1, {0, 0, 0, 1}).ok());
        device_->set_viewport({0, 0, s.width, s.height});
        DrawState st_state;
        st_state.cull_back_faces = cull;
        device_->draw_mesh(*mesh, draw_uniforms(st, s), st_state);
        return std::move(device_->end_frame()).value();
    };
    const Image culled = draw(true), all = draw(false);
    int covered = 0;
    for (std::size_t i = 0; i < culled.rgba.size(); i += 4) covered += culled.rgba[i] > 0;
    EXPECT_GT(covered, 2000);
    // Equal up to the odd pixel where coplanar faces meet.
    EXPECT_LE(differing(culled, all), covered / 200);
    // With the winding reversed (mirror the model), back-face culling removes
    // the faces toward the observer: the picture changes.
    StageMatrices mirrored = st;
    Mat4 flip = Mat4::identity();
    flip(0, 0) = -1;
    mirrored.object_to_world = st.object_to_world * flip;
    EXPECT_TRUE(device_->begin_frame(s.width, s.height, 1, {0, 0, 0, 1}).ok());
    device_->set_viewport({0, 0, s.width, s.height});
    device_->draw_mesh(*mesh, draw_uniforms(mirrored, s), DrawState{});
    const Image inside_out = std::move(device_->end_frame()).value();
    EXPECT_GT(differing(inside_out, all), covered / 4);
}

TEST_F(Gl, MultisamplingSoftensEdges) {
    MeshUpload up;
    up.vertices = {{{-0.9f, -0.7f, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}},
                   {{0.8f, -0.9f, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}},
                   {{0.1f, 0.85f, 0}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}}};
    up.indices = {0, 1, 2};
    up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, true}};
    auto mesh = device_->create_mesh(up);
    ASSERT_TRUE(mesh.ok());
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;  // flat white: any grey pixel is partial coverage
    StageMatrices identity;
    const auto levels = [&](int samples) {
        EXPECT_TRUE(device_->begin_frame(200, 200, samples, {0, 0, 0, 1}).ok());
        device_->set_viewport({0, 0, 200, 200});
        device_->draw_mesh(*mesh, draw_uniforms(identity, s), DrawState{false, false, false, false});
        const Image image = std::move(device_->end_frame()).value();
        std::set<int> seen;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) seen.insert(image.rgba[i]);
        return seen.size();
    };
    EXPECT_EQ(levels(1), 2u);  // black and white only
    EXPECT_GT(levels(4), 3u);  // coverage shades along the edges
}

TEST_F(Gl, DepthRunsFromZeroAtNearToOneAtFar) {
    // Eye space is the world here (identity stages but the perspective): a
    // screen-filling triangle just inside the near plane is drawn, one just
    // in front of it is clipped (z_ndc < 0), as is one just beyond far.
    FrameSpec s = spec("quat:1,0,0,0", "quat:1,0,0,0");
    s.ambient = 1.0;
    const double n = 0.5, f = 10.0;
    const auto coverage = [&](double z) {
        MeshUpload up;
        const float zf = float(z), k = float(3 * z);
        up.vertices = {{{-k, -k, zf}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}},
                       {{k, -k, zf}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}},
                       {{0, k, zf}, {0, 0, -1}, {1, 1, 1, 1}, {0, 0}}};
        up.indices = {0, 1, 2};
        up.parts = {MeshPart{0, 3, {1, 1, 1, 1}, -1, false, true}};
        auto mesh = device_->create_mesh(up);
        StageMatrices st;
        st.eye_to_clip = eye_to_clip({Degrees(60), FovAxis::Vertical, 1.0, n, f});
        EXPECT_TRUE(device_->begin_frame(64, 64, 1, {0, 0, 0, 1}).ok());
        device_->set_viewport({0, 0, 64, 64});
        device_->draw_mesh(*mesh, draw_uniforms(st, s), DrawState{true, true, false, false});
        const Image image = std::move(device_->end_frame()).value();
        int lit = 0;
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] > 0;
        return lit;
    };
    EXPECT_GT(coverage(1.1 * n), 1000);
    EXPECT_EQ(coverage(0.9 * n), 0);
    EXPECT_GT(coverage(0.99 * f), 1000);
    EXPECT_EQ(coverage(1.01 * f), 0);
}

TEST_F(Gl, TransparentBackgroundHasZeroAlphaAroundAnOpaqueModel) {
    FrameSpec s = spec("fixed:xyz:10,20,30", "fixed:xyz:10,20,30");
    s.layout = Layout::Single;
    s.methods = {Method::Slerp};
    s.transparent = true;
    s.overlays = Scenario::Overlays{false, false, false, false, false, false, false};
    const Image image = render(s);
    EXPECT_EQ(image.pixel(0, 0)[3], 0);
    EXPECT_EQ(image.pixel(s.width - 1, s.height - 1)[3], 0);
    const std::uint8_t* centre = image.pixel(s.width / 2, s.height / 2);
    EXPECT_EQ(centre[3], 255);
}

TEST_F(Gl, RenderingTwiceGivesTheSameBytes) {
    FrameSpec s = spec("fixed:xyz:0,90,0", "fixed:xyz:90,45,90");
    const Image a = render(s), b = render(s);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST_F(Gl, MatrixLerpAtItsSingularPointStaysFinite) {
    // Halfway between +90 and -90 about y the matrix flattens the aircraft
    // onto a line: nothing NaN, and the frame still draws the other methods.
    FrameSpec s = spec("axis:0,1,0:90", "axis:0,1,0:-90");
    const Image image = render(s);
    int lit = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] > 200;
    EXPECT_GT(lit, 100);
}

}  // namespace
}  // namespace attitude::render
