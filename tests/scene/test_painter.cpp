// render::Painter on the recording device: it draws a plan exactly, in
// order, and decides nothing; it uploads a model once and frees it when the
// last reference goes (the viewer switching models); and the calls it makes
// are the plan's, for layouts, overlays, labels and the round-off frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "core/orientation_spec.hpp"
#include "render/drawn_area.hpp"
#include "render/frame_checks.hpp"
#include "render/painter.hpp"
#include "render/recording_device.hpp"
#include "scene/shot.hpp"

namespace attitude::render {
namespace {

using Verb = RecordedCall::Verb;

const scene::ModelRef& aircraft() {
    static const scene::ModelRef model = [] {
        auto m = scene::load_scenario_model(Scenario{}, ATTITUDE_DATA_DIR);
        EXPECT_TRUE(m) << m.error().message;
        return scene::share_model(std::move(m).value());
    }();
    return model;
}

Scenario gimbal_lock_row() {
    Scenario s;
    s.keys.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    s.keys.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    s.image.width = 640;
    s.image.height = 360;
    return s;
}

scene::Plan plan_of(const Scenario& s, const scene::ModelRef& model, std::size_t image = 0) {
    auto shot = scene::Shot::create(s, model);
    EXPECT_TRUE(shot) << shot.error().message;
    return shot->plan(image);
}

std::string said(const std::vector<RecordedCall>& calls) {
    std::string s;
    for (const auto& c : calls)
        s += verb_name(c.verb) + " ";
    return s;
}

// The calls a plan must become, drawn by hand from the plan: begin, per
// viewport its viewport and draws in order, the frame layer, the UI, end.
void expect_drawn_exactly(const scene::Plan& plan, const std::vector<RecordedCall>& frame,
                          bool ui) {
    std::size_t i = 0;
    const auto next = [&](Verb v) -> const RecordedCall& {
        while (i < frame.size() &&
               (frame[i].verb == Verb::UpdateGeometry || frame[i].verb == Verb::CreateGeometry))
            ++i;
        EXPECT_LT(i, frame.size()) << "missing " << verb_name(v) << " in " << said(frame);
        static const RecordedCall none;
        if (i >= frame.size()) return none;
        EXPECT_EQ(frame[i].verb, v) << "call " << i << " of " << said(frame);
        return frame[i++];
    };
    const RecordedCall& begin = next(Verb::BeginFrame);
    EXPECT_EQ(begin.rect, (Rect{0, 0, plan.width, plan.height}));
    EXPECT_EQ(begin.samples, plan.samples);
    EXPECT_EQ(begin.clear, plan.clear);
    for (const scene::ViewportPlan& vp : plan.viewports) {
        EXPECT_EQ(next(Verb::SetViewport).rect, vp.rect);
        for (const scene::Draw& d : vp.draws) {
            if (const auto* m = std::get_if<scene::MeshDraw>(&d)) {
                const RecordedCall& c = next(Verb::DrawMesh);
                EXPECT_EQ(c.uniforms.object_to_world, m->uniforms.object_to_world);
                EXPECT_EQ(c.uniforms.eye_to_clip, m->uniforms.eye_to_clip);
                EXPECT_EQ(c.state, m->state);
                EXPECT_EQ(c.opacity, m->opacity);
            } else {
                const auto& g = std::get<scene::GeometryDraw>(d);
                const RecordedCall& c = next(Verb::DrawGeometry);
                EXPECT_EQ(c.topology, g.topology);
                EXPECT_EQ(c.vertices.size(), g.vertices.size());
                EXPECT_EQ(c.uniforms.world_to_eye, g.uniforms.world_to_eye);
                EXPECT_EQ(c.state, g.state);
            }
        }
    }
    if (!plan.frame_lines.empty()) {
        EXPECT_EQ(next(Verb::SetViewport).rect, (Rect{0, 0, plan.width, plan.height}));
        const RecordedCall& c = next(Verb::DrawGeometry);
        EXPECT_EQ(c.vertices.size(), plan.frame_lines.size());
        EXPECT_FALSE(c.state.depth_test);
    }
    // Where the draws reached, after the last of them: at most a rectangle
    // per viewport and one for the frame's lines, each inside the frame.
    const RecordedCall& area = next(Verb::SetDrawnArea);
    EXPECT_LE(area.rects.size(), plan.viewports.size() + (plan.frame_lines.empty() ? 0 : 1));
    for (const Rect& r : area.rects) {
        EXPECT_TRUE(r.width > 0 && r.height > 0 && r.x >= 0 && r.y >= 0 &&
                    r.x + r.width <= plan.width && r.y + r.height <= plan.height)
            << r.x << "," << r.y << " " << r.width << "x" << r.height;
    }
    if (!plan.labels.empty()) {
        // After every line: the labels as one list of quads on the font's
        // atlas, each run cut to its viewport.
        const RecordedCall& text = next(Verb::DrawUi);
        EXPECT_GT(text.ui.vertices.size(), 0u);
        std::size_t with_clip = 0;
        for (const UiCommand& c : text.ui.commands) {
            EXPECT_GE(c.texture, 0);
            for (const scene::TextRun& run : plan.labels)
                with_clip += run.clip == c.clip && run.clip.width > 0;
        }
        EXPECT_GE(with_clip, plan.labels.size()) << "every run's commands carry its clip";
    }
    if (ui) {
        next(Verb::DrawUi);
    }
    next(Verb::EndFrame);
    EXPECT_EQ(i, frame.size()) << said(frame);
}

// The drawn area the painter reports (Device::set_drawn_area) holds every
// vertex of every draw where the stages put it, and for the aircraft of a
// row it is a small part of the frame: the resolve skips the rest.
TEST(Painter, TellsTheDeviceWhereTheDrawsReached) {
    RecordingDevice device;
    Painter painter(device);
    const scene::Plan plan = plan_of(gimbal_lock_row(), aircraft());
    ASSERT_TRUE(painter.draw(plan));
    const std::vector<RecordedCall> frame = device.last_frame();
    const auto area = std::find_if(frame.begin(), frame.end(), [](const RecordedCall& c) {
        return c.verb == Verb::SetDrawnArea;
    });
    ASSERT_NE(area, frame.end()) << said(frame);
    ASSERT_EQ(area->rects.size(), plan.viewports.size());
    const auto inside = [](const PixelBox& p, const Rect& r) {
        return p.x0 >= r.x && p.y0 >= r.y && p.x1 <= r.x + r.width && p.y1 <= r.y + r.height;
    };
    std::int64_t area_pixels = 0;
    for (const Rect& r : area->rects)
        area_pixels += std::int64_t{r.width} * r.height;
    std::size_t viewports = 0, vertices = 0;
    Rect vp;
    for (const RecordedCall& c : frame) {
        if (c.verb == Verb::SetViewport) vp = c.rect, ++viewports;
        if (c.verb != Verb::DrawMesh && c.verb != Verb::DrawGeometry) continue;
        ASSERT_GT(viewports, 0u);
        ASSERT_LE(viewports, area->rects.size());
        const Rect& reached = area->rects[viewports - 1];
        // Each vertex alone, through the same stages, unpadded: inside.
        std::vector<std::array<float, 3>> at;
        if (c.verb == Verb::DrawMesh) {
            for (const MeshVertex& v : device.mesh(c.id).vertices)
                at.push_back({v.position[0], v.position[1], v.position[2]});
        } else {
            for (const LineVertex& v : c.vertices)
                at.push_back({v.position[0], v.position[1], v.position[2]});
        }
        for (const auto& p : at) {
            const PixelBox landed = drawn_box(c.uniforms, {p}, vp, plan.width, plan.height, 0.0);
            if (landed.empty()) continue;  // outside the viewport
            ++vertices;
            ASSERT_TRUE(inside(landed, reached))
                << verb_name(c.verb) << " in viewport " << viewports;
        }
    }
    EXPECT_GT(vertices, 1000u);
    EXPECT_EQ(viewports, plan.viewports.size());
    // The five aircraft of a 640x360 row cover well under half of it.
    EXPECT_LT(area_pixels, std::int64_t{plan.width} * plan.height / 2);
    EXPECT_GT(area_pixels, std::int64_t{plan.width} * plan.height / 20);
}

TEST(Painter, DrawsTheRowPlanExactly) {
    RecordingDevice device;
    Painter painter(device);
    const scene::Plan plan = plan_of(gimbal_lock_row(), aircraft());
    auto image = painter.draw_image(plan);
    ASSERT_TRUE(image) << image.error().message;
    EXPECT_EQ(image->width, 640);
    EXPECT_EQ(image->height, 360);
    std::vector<RecordedCall> frame = device.last_frame();
    ASSERT_FALSE(frame.empty());
    EXPECT_EQ(frame.back().verb, Verb::ReadPixels);  // after the frame, its own verb
    frame.pop_back();
    expect_drawn_exactly(plan, frame, false);
}

TEST(Painter, DrawsGridsSingleViewportsAndBareFrames) {
    Scenario grid = gimbal_lock_row();
    grid.layout = Layout::Grid;
    grid.t = {0, 0.5, 1};
    Scenario single = gimbal_lock_row();
    single.layout = Layout::Single;
    single.methods = {Method::ExpMapLerp};
    Scenario bare = gimbal_lock_row();
    bare.overlays = [] {
        Scenario::Overlays o;
        o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts = o.nose_path =
            o.rotation_axis = false;
        return o;
    }();
    Scenario grounded = gimbal_lock_row();
    grounded.overlays.ground_grid = true;
    for (const Scenario* s : {&grid, &single, &bare, &grounded}) {
        RecordingDevice device;
        Painter painter(device);
        const scene::Plan plan = plan_of(*s, aircraft());
        ASSERT_TRUE(painter.draw(plan));
        expect_drawn_exactly(plan, device.last_frame(), false);
    }
}

TEST(Painter, DrawsTheRoundoffPlanExactly) {
    auto preset = load_preset("round-off", std::string(ATTITUDE_DATA_DIR) + "/scenarios");
    ASSERT_TRUE(preset);
    Scenario s = std::move(preset).value();
    s.roundoff->frames = 360;
    RecordingDevice device;
    Painter painter(device);
    const scene::Plan plan = plan_of(s, aircraft());
    ASSERT_TRUE(painter.draw(plan));
    const auto frame = device.last_frame();
    expect_drawn_exactly(plan, frame, false);
    // The moon is geometry of its own: the model's mesh is never uploaded.
    EXPECT_EQ(device.live_objects().meshes, 0u);
}

TEST(Painter, TheUiGoesLastAndDrawReadsNoPixels) {
    RecordingDevice device;
    Painter painter(device);
    const scene::Plan plan = plan_of(gimbal_lock_row(), aircraft());
    const UiDrawList ui;
    ASSERT_TRUE(painter.draw(plan, &ui));
    expect_drawn_exactly(plan, device.last_frame(), true);  // no read_pixels in it
}

TEST(Painter, LabelsBecomeGlyphQuadsOnTheFontAtlasWhereTheRunSays) {
    RecordingDevice device;
    Painter painter(device);
    scene::Plan plan;
    plan.width = 200;
    plan.height = 100;
    scene::TextRun run;
    run.text = "I";
    run.x = 50, run.y = 20, run.size = 20;
    run.color = {1, 0, 0, 1};
    run.halo = {0, 0, 1, 1};
    run.clip = {40, 10, 100, 60};
    plan.labels.push_back(run);
    ASSERT_TRUE(painter.draw(plan));
    const auto frame = device.last_frame();
    const RecordedCall* ui = nullptr;
    for (const auto& c : frame)
        if (c.verb == Verb::DrawUi) ui = &c;
    ASSERT_NE(ui, nullptr);
    // The atlas, made before the frame: nearest sampling, texel for pixel.
    int atlas = -1;
    for (const auto& c : device.calls())
        if (c.verb == Verb::CreateTexture) {
            atlas = c.id;
            EXPECT_TRUE(c.texture.nearest);
        }
    ASSERT_GE(atlas, 0);
    // Halo first, then ink; both on the atlas, both cut to the run's clip.
    ASSERT_EQ(ui->ui.commands.size(), 2u);
    const auto font = LabelFont::create(20);
    ASSERT_TRUE(font);
    const std::uint32_t halo = 0xffff0000u, ink = 0xff0000ffu;  // r in the low byte
    for (std::size_t k = 0; k < 2; ++k) {
        const UiCommand& c = ui->ui.commands[k];
        EXPECT_EQ(c.texture, atlas);
        EXPECT_EQ(c.clip, run.clip);
        EXPECT_EQ(c.index_count, 6u) << "one glyph, one quad";
        for (std::uint32_t i = c.first_index; i < c.first_index + c.index_count; ++i) {
            const UiVertex& v = ui->ui.vertices[ui->ui.indices[i]];
            EXPECT_EQ(v.rgba, k == 0 ? halo : ink);
            // On whole pixels, right of and below the corner less the halo,
            // within one advance and one line of it.
            EXPECT_EQ(v.x, std::floor(v.x));
            EXPECT_EQ(v.y, std::floor(v.y));
            const float r = float(font->halo_radius());
            EXPECT_GE(v.x, 50 - r);
            EXPECT_GE(v.y, 20 - r);
            EXPECT_LE(v.x, 50 + float(font->glyph('I').advance) + r);
            EXPECT_LE(v.y, 20 + float(font->line_height()) + r);
        }
    }
    // A clear halo draws no halo quads.
    plan.labels[0].halo = {0, 0, 0, 0};
    ASSERT_TRUE(painter.draw(plan));
    for (const auto& c : device.last_frame())
        if (c.verb == Verb::DrawUi) {
            EXPECT_EQ(c.ui.commands.size(), 1u);
        }
}

TEST(Painter, UploadsAModelOnceAndReusesItsOverlayBuffers) {
    RecordingDevice device;
    Painter painter(device);
    Scenario s = gimbal_lock_row();
    s.frames = 4;
    s.t.clear();
    auto shot = scene::Shot::create(s, aircraft());
    ASSERT_TRUE(shot);
    for (std::size_t i = 0; i < shot->image_count(); ++i)
        ASSERT_TRUE(painter.draw(shot->plan(i)));
    int meshes = 0, geometries_after_first = 0;
    bool first_done = false;
    for (const auto& c : device.calls()) {
        meshes += c.verb == Verb::CreateMesh;
        if (c.verb == Verb::EndFrame) first_done = true;
        if (first_done) geometries_after_first += c.verb == Verb::CreateGeometry;
    }
    EXPECT_EQ(meshes, 1);
    EXPECT_EQ(geometries_after_first, 0);
    EXPECT_EQ(painter.cached_models(), 1u);
    // The upload is the model: every primitive a part, every index.
    const MeshUpload& up = device.mesh(1);
    EXPECT_EQ(up.parts.size(), aircraft().model->primitives.size());
    EXPECT_EQ(up.indices.size(), 3 * aircraft().model->triangle_count());
}

TEST(Painter, SwitchingModelsFiftyTimesLeavesTheLiveObjectsWhereTheyStarted) {
    RecordingDevice device;
    const LiveObjects at_start = device.live_objects();
    {
        Painter painter(device);
        // A textured model, so that textures are counted too.
        model::Model textured = *aircraft().model;
        const std::vector<std::uint8_t> texels(4 * 4 * 4, 200);
        textured.textures.push_back(
            {"t", 4, 4, texels, true, false, false, true, true});  // mirrored in t
        textured.materials.push_back({});
        textured.materials.back().base_color_texture = 0;
        textured.primitives.front().material = static_cast<int>(textured.materials.size() - 1);
        textured.primitives.front().texcoords.assign(textured.primitives.front().positions.size(),
                                                     {0.5f, 0.5f});

        scene::ModelRef current = scene::share_model(textured);
        ASSERT_TRUE(painter.draw(plan_of(gimbal_lock_row(), current)));
        const LiveObjects one_model = device.live_objects();
        EXPECT_EQ(one_model.meshes, 1u);
        EXPECT_EQ(one_model.textures, 2u);  // the model's, and the labels' atlas
        for (int i = 0; i < 50; ++i) {
            current = scene::share_model(textured);  // the viewer opening another file
            ASSERT_TRUE(painter.draw(plan_of(gimbal_lock_row(), current)));
            EXPECT_EQ(device.live_objects(), one_model) << "after switch " << i;
        }
        EXPECT_EQ(painter.cached_models(), 1u);
        // The texture's sampling reaches the device as the model says.
        for (const auto& c : device.calls())
            if (c.verb == Verb::CreateTexture && c.texture.width == 4) {  // not the atlas
                EXPECT_EQ(c.texture.wrap_s, Wrap::Repeat);
                EXPECT_EQ(c.texture.wrap_t, Wrap::MirroredRepeat);
                EXPECT_TRUE(c.texture.nearest);
            }
        // Held elsewhere (two shots of one model), a model stays.
        const scene::ModelRef kept = current;
        current = scene::share_model(textured);
        ASSERT_TRUE(painter.draw(plan_of(gimbal_lock_row(), current)));
        EXPECT_EQ(painter.cached_models(), 2u);
        EXPECT_EQ(painter.release_unused(), 0u);
    }
    EXPECT_EQ(device.live_objects(), at_start) << "the painter frees all it made";
}

TEST(Painter, BlendedMaterialsReachTheDeviceLastAndMarked) {
    model::Model m = *aircraft().model;
    ASSERT_GE(m.primitives.size(), 2u);
    model::Material glass;
    glass.base_color = {0.6f, 0.8f, 1.0f, 0.4f};
    glass.blend = true;
    m.materials.push_back(glass);
    m.primitives.front().material =
        static_cast<int>(m.materials.size() - 1);  // the first primitive
    const MeshUpload up = mesh_upload(m, {});
    ASSERT_EQ(up.parts.size(), m.primitives.size());
    EXPECT_TRUE(up.parts.back().blend) << "the blended part is drawn after the opaque ones";
    EXPECT_EQ(up.parts.back().first_index, 0u) << "it is the first primitive's indices";
    EXPECT_FLOAT_EQ(up.parts.back().base_color.a, 0.4f);
    for (std::size_t i = 0; i + 1 < up.parts.size(); ++i)
        EXPECT_FALSE(up.parts[i].blend) << i;
    EXPECT_EQ(
        part_state(DrawState{}, up.parts.back()),
        (DrawState{
            .depth_test = true, .depth_write = false, .cull_back_faces = true, .blend = true}));
    EXPECT_EQ(part_state(DrawState{}, up.parts.front()), DrawState{});
}

TEST(Painter, AFailedUploadBeginsNoFrame) {
    RecordingDevice device;
    Painter painter(device);
    model::Model broken = *aircraft().model;
    broken.textures.push_back(
        {"empty", 0, 0, {}, true, true, false, false, false});  // no pixels: refused
    auto image = painter.draw(plan_of(gimbal_lock_row(), scene::share_model(broken)));
    ASSERT_FALSE(image);
    for (const auto& c : device.calls())
        EXPECT_NE(c.verb, Verb::BeginFrame);
    EXPECT_EQ(device.live_objects(), LiveObjects{});
}

}  // namespace
}  // namespace attitude::render
