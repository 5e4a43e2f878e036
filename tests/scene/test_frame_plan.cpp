// The interpolation frame's plan (scene/frame.hpp, scene/shot.hpp) on the
// CPU: layouts, stages, overlays, labels, and which scenario makes which
// images. The recording-device tests (test_painter.cpp) then show that the
// painter draws exactly this.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/orientation_spec.hpp"
#include "scene/shot.hpp"

namespace attitude::scene {
namespace {

Scenario two_keys(const char* from = "fixed:xyz:0,90,0", const char* to = "fixed:xyz:90,45,90") {
    Scenario s;
    s.keys.from = *parse_orientation_spec(from);
    s.keys.to = *parse_orientation_spec(to);
    return s;
}

// A model the plan never reads (it only passes it on to the painter).
ModelRef empty_model() {
    return share_model(model::Model{});
}

Plan plan_of(const Scenario& s, std::size_t image = 0) {
    auto shot = Shot::create(s, empty_model());
    EXPECT_TRUE(shot) << shot.error().message;
    return shot->plan(image);
}

std::vector<const MeshDraw*> meshes(const ViewportPlan& vp) {
    std::vector<const MeshDraw*> out;
    for (const Draw& d : vp.draws)
        if (const auto* m = std::get_if<MeshDraw>(&d)) out.push_back(m);
    return out;
}

std::size_t line_vertices(const ViewportPlan& vp) {
    std::size_t n = 0;
    for (const Draw& d : vp.draws)
        if (const auto* g = std::get_if<GeometryDraw>(&d))
            n += g->topology == Topology::Lines ? g->vertices.size() : 0;
    return n;
}

TEST(LayoutCells, RowsTileAnOddWidthExactly) {
    const std::vector<Method> five(kFiveMethods.begin(), kFiveMethods.end());
    const auto cells = layout_cells(Layout::Row, five, {0.5}, 1283, 611);
    ASSERT_EQ(cells.size(), 5u);
    int x = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        EXPECT_EQ(cells[i].rect.x, x);
        EXPECT_EQ(cells[i].rect.y, 0);
        EXPECT_EQ(cells[i].rect.height, 611);
        EXPECT_GE(cells[i].rect.width, 256);
        EXPECT_LE(cells[i].rect.width, 257);
        EXPECT_EQ(cells[i].method, five[i]);
        x += cells[i].rect.width;
    }
    EXPECT_EQ(x, 1283);
}

TEST(LayoutCells, GridPutsMethodsDownAndTAcross) {
    const std::vector<Method> two{Method::Slerp, Method::FixedLerp};
    const auto cells = layout_cells(Layout::Grid, two, {0, 0.5, 1}, 300, 200);
    ASSERT_EQ(cells.size(), 6u);
    EXPECT_EQ(cells[0].rect, (Rect{0, 0, 100, 100}));
    EXPECT_EQ(cells[2].rect, (Rect{200, 0, 100, 100}));
    EXPECT_EQ(cells[3].rect, (Rect{0, 100, 100, 100}));
    EXPECT_EQ(cells[4].method, Method::FixedLerp);
    EXPECT_EQ(cells[4].t, 0.5);
    EXPECT_EQ(cells[5].t, 1.0);
}

TEST(LayoutCells, SingleIsTheWholeFrameAndNothingIsNothing) {
    const auto one =
        layout_cells(Layout::Single, {Method::ExpMapLerp, Method::Slerp}, {0.3, 0.7}, 640, 480);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].rect, (Rect{0, 0, 640, 480}));
    EXPECT_EQ(one[0].method, Method::ExpMapLerp);
    EXPECT_EQ(one[0].t, 0.3);
    EXPECT_TRUE(layout_cells(Layout::Row, {}, {0.5}, 640, 480).empty());
}

TEST(FrameSpecDefaults, AreTheDefaultScenarios) {
    const FrameSpec spec;
    const Scenario s;
    const FrameSpec from_scenario = frame_spec(two_keys(), 0);
    EXPECT_EQ(spec.observer.eye, s.observer.eye);
    EXPECT_EQ(spec.observer.eye, from_scenario.observer.eye);
    EXPECT_EQ(spec.angle_of_view.value, from_scenario.angle_of_view.value);
    EXPECT_EQ(spec.fov_axis, from_scenario.fov_axis);
    EXPECT_EQ(spec.fov_on_smaller_side, from_scenario.fov_on_smaller_side);
    EXPECT_EQ(spec.ambient, s.lighting.ambient);
    EXPECT_EQ(spec.light_direction, s.lighting.direction);
    EXPECT_EQ(spec.width, s.image.width);
    EXPECT_EQ(spec.samples, s.image.samples);
    EXPECT_EQ(spec.background, from_scenario.background);
    EXPECT_EQ(spec.overlays, s.overlays);
    EXPECT_EQ(spec.methods, s.methods);
}

TEST(FramePlan, EachViewportDrawsTheInterpolatedModelThenOverlaysThenGhosts) {
    Scenario s = two_keys();
    s.t = {0.25};
    const Plan plan = plan_of(s);
    EXPECT_EQ(plan.width, s.image.width);
    EXPECT_EQ(plan.height, s.image.height);
    EXPECT_EQ(plan.samples, s.image.samples);
    ASSERT_EQ(plan.viewports.size(), s.methods.size());
    const FrameSpec spec = frame_spec(s, 0);
    for (std::size_t i = 0; i < plan.viewports.size(); ++i) {
        const ViewportPlan& vp = plan.viewports[i];
        SCOPED_TRACE(std::string(method_id(*vp.method)));
        EXPECT_EQ(vp.method, s.methods[i]);
        EXPECT_EQ(vp.t, 0.25);
        const Mat3 r =
            interpolate(*vp.method, *s.keys.from, *s.keys.to, 0.25, interpolation_options(s))
                .matrix;
        const StageMatrices expected = stage_matrices(spec, vp.rect, r);
        EXPECT_EQ(vp.stages.object_to_world, expected.object_to_world);
        EXPECT_EQ(vp.stages.eye_to_clip, expected.eye_to_clip);
        // The model, the overlay lines, the two ghosts: in that order.
        ASSERT_EQ(vp.draws.size(), 4u);
        const auto* model = std::get_if<MeshDraw>(&vp.draws[0]);
        ASSERT_TRUE(model);
        EXPECT_EQ(model->opacity, 1.0f);
        EXPECT_EQ(model->state, DrawState{});
        EXPECT_EQ(model->uniforms.object_to_world,
                  expected.object_to_world.to_column_major_float());
        const auto* lines = std::get_if<GeometryDraw>(&vp.draws[1]);
        ASSERT_TRUE(lines);
        EXPECT_EQ(lines->topology, Topology::Lines);
        EXPECT_EQ(lines->uniforms.object_to_world, Mat4::identity().to_column_major_float());
        EXPECT_FALSE(lines->state.cull_back_faces);
        for (int k = 0; k < 2; ++k) {
            const auto* ghost = std::get_if<MeshDraw>(&vp.draws[2 + static_cast<std::size_t>(k)]);
            ASSERT_TRUE(ghost);
            EXPECT_FLOAT_EQ(ghost->opacity, 0.22f);
            EXPECT_TRUE(ghost->state.blend);
            EXPECT_FALSE(ghost->state.depth_write);
            const Mat3 key = (k == 0 ? *s.keys.from : *s.keys.to).matrix();
            EXPECT_EQ(ghost->uniforms.object_to_world, Mat4::affine(key).to_column_major_float());
        }
    }
}

TEST(FramePlan, EachOverlayAddsItsOwnLinesAndNothingElse) {
    Scenario s = two_keys();
    s.overlays = [] {
        Scenario::Overlays o;  // every overlay off: the model alone
        o.labels = o.world_axes = o.ground_grid = o.local_axes = o.key_ghosts = o.nose_path =
            o.rotation_axis = false;
        return o;
    }();
    const Plan bare = plan_of(s);
    for (const ViewportPlan& vp : bare.viewports) {
        ASSERT_EQ(vp.draws.size(), 1u) << "only the model";
        EXPECT_EQ(line_vertices(vp), 0u);
    }
    EXPECT_TRUE(bare.labels.empty());
    const auto with = [&](auto set) {
        Scenario t = s;
        set(t.overlays);
        return plan_of(t);
    };
    // Vertex counts: three axes, a 9 x 2 grid of lines, 64 path segments.
    const Plan world = with([](Scenario::Overlays& o) { o.world_axes = true; });
    const Plan grid = with([](Scenario::Overlays& o) { o.ground_grid = true; });
    const Plan local = with([](Scenario::Overlays& o) { o.local_axes = true; });
    const Plan path = with([](Scenario::Overlays& o) { o.nose_path = true; });
    const Plan axis = with([](Scenario::Overlays& o) { o.rotation_axis = true; });
    const Plan ghosts = with([](Scenario::Overlays& o) { o.key_ghosts = true; });
    for (std::size_t i = 0; i < s.methods.size(); ++i) {
        EXPECT_EQ(line_vertices(world.viewports[i]), 6u);
        EXPECT_EQ(line_vertices(grid.viewports[i]), 36u);
        EXPECT_EQ(line_vertices(local.viewports[i]), 6u);
        EXPECT_EQ(line_vertices(path.viewports[i]), 128u);
        EXPECT_EQ(line_vertices(axis.viewports[i]),
                  s.methods[i] == Method::AxisAngleLerp ? 2u : 0u);
        EXPECT_EQ(meshes(ghosts.viewports[i]).size(), 3u);
        EXPECT_EQ(line_vertices(ghosts.viewports[i]), 0u);
    }
    // The local axes are the columns of the interpolated matrix, 1.25 long.
    const ViewportPlan& slerp = local.viewports[3];
    ASSERT_EQ(slerp.method, Method::Slerp);
    const Mat3 r =
        interpolate(Method::Slerp, *s.keys.from, *s.keys.to, 0.5, interpolation_options(s)).matrix;
    const auto& v = std::get<GeometryDraw>(slerp.draws[1]).vertices;
    EXPECT_FLOAT_EQ(v[1].position[0], float(1.25 * r(0, 0)));
    EXPECT_FLOAT_EQ(v[1].position[1], float(1.25 * r(1, 0)));
    EXPECT_FLOAT_EQ(v[5].position[2], float(1.25 * r(2, 2)));
}

TEST(FramePlan, LabelsAreTextRunsInsideTheirViewports) {
    Scenario s = two_keys();
    const Plan plan = plan_of(s);
    ASSERT_EQ(plan.labels.size(), plan.viewports.size());
    for (std::size_t i = 0; i < plan.labels.size(); ++i) {
        const TextRun& run = plan.labels[i];
        const Rect& r = plan.viewports[i].rect;
        EXPECT_EQ(
            run.text.rfind(std::string(method_id(*plan.viewports[i].method)) + "  t=0.50\n", 0), 0u)
            << run.text;
        EXPECT_GT(run.x, float(r.x));
        EXPECT_LT(run.x, float(r.x + r.width));
        EXPECT_GT(run.y, 0.0f);
        // One size for the frame, the image height / 40 (at least 12) at
        // most, and the longest line's advance fits the viewport at it.
        EXPECT_EQ(run.size, plan.labels[0].size);
        EXPECT_LE(run.size, std::max(12.0f, float(s.image.height) / 40 + 0.5f));
        EXPECT_GE(run.size, 9.0f);
        EXPECT_LE(run.x + run.size * float(kLabelAdvancePerEm) * float(longest_line(run.text)),
                  float(r.x + r.width))
            << run.text;
        EXPECT_EQ(run.clip, r) << "a label draws inside its own viewport only";
        // On the default dark background: the light ink, with a halo of the background.
        const Rgba& bg = s.image.background;
        EXPECT_EQ(run.color, label_inks(Color{float(bg.r), float(bg.g), float(bg.b), 1}).main);
        EXPECT_EQ(run.halo.a, 1.0f);
    }
    // What each label says (the chapter's gimbal-lock keys at t = 0.5).
    EXPECT_EQ(plan.labels[0].text, "matrix  t=0.50\ndet 0.854 err 0.207");
    EXPECT_EQ(plan.labels[3].text, "slerp  t=0.50\n22.5 of 45.0 deg");
    EXPECT_EQ(plan.labels[1].text, "fixed  t=0.50\n17.1 deg from slerp");
}

TEST(FramePlan, LabelsTakeTheScenariosSizeAndColourAndAHaloThatReadsOnAnything) {
    Scenario s = two_keys();
    s.image.width = 1920, s.image.height = 1080;
    // Default: the height / 40 (27 at 1080 rows), the longest label fitting.
    EXPECT_EQ(plan_of(s).labels[0].size, 27.0f);
    s.overlays.label_size = 30;
    for (const TextRun& run : plan_of(s).labels)
        EXPECT_EQ(run.size, 30.0f);
    s.overlays.label_color = Rgba{1, 0, 0, 1};
    for (const TextRun& run : plan_of(s).labels)
        EXPECT_EQ(run.color, (Color{1, 0, 0, 1}));
    // On white: the dark ink, haloed in white.
    s.overlays.label_color.reset();
    s.image.background = {1, 1, 1, 1};
    const Plan white = plan_of(s);
    EXPECT_EQ(white.labels[0].color, label_inks({1, 1, 1, 1}).main);
    EXPECT_LT(white.labels[0].color.r, 0.1f);
    EXPECT_EQ(white.labels[0].halo, (Color{1, 1, 1, 1}));
    // Transparent: a halo that contrasts with the ink, whatever is behind.
    s.image.transparent = true;
    EXPECT_EQ(plan_of(s).labels[0].halo, (Color{1, 1, 1, 0.9f}));
    s.image.background = {0.1, 0.1, 0.1, 1};
    EXPECT_EQ(plan_of(s).labels[0].halo, (Color{0, 0, 0, 0.9f}));
    // Narrow viewports: one smaller size for all, never below 9 pixels.
    Scenario narrow = two_keys();
    narrow.image.width = 1280, narrow.image.height = 720;
    narrow.methods = {Method::MatrixLerp, Method::FixedLerp,  Method::AxisAngleLerp,
                      Method::Slerp,      Method::ExpMapLerp, Method::MatrixLerpOrtho,
                      Method::EulerLerp,  Method::Nlerp};
    const Plan crowded = plan_of(narrow);
    for (const TextRun& run : crowded.labels) {
        EXPECT_EQ(run.size, crowded.labels[0].size);
        EXPECT_LE(run.x + run.size * float(kLabelAdvancePerEm) * float(longest_line(run.text)),
                  float(run.clip.x + run.clip.width))
            << run.text;
    }
    EXPECT_LT(crowded.labels[0].size, 18.0f);
    EXPECT_GE(crowded.labels[0].size, 9.0f);
    narrow.methods.resize(3);
    for (const TextRun& run : plan_of(narrow).labels)
        EXPECT_EQ(run.size, 18.0f);  // 720 / 40: room enough
}

TEST(FramePlan, OnALightBackgroundEveryLineHasThreeToOneContrast) {
    Scenario s = two_keys();
    const auto lines_of = [](const Plan& p) {
        std::vector<LineVertex> all;
        for (const ViewportPlan& vp : p.viewports)
            for (const Draw& d : vp.draws)
                if (const auto* g = std::get_if<GeometryDraw>(&d);
                    g && g->topology == Topology::Lines)
                    all.insert(all.end(), g->vertices.begin(), g->vertices.end());
        return all;
    };
    const auto luminance = [](const LineVertex& v) {
        return 0.2126 * double(v.color[0]) + 0.7152 * double(v.color[1]) +
               0.0722 * double(v.color[2]);
    };
    const std::vector<LineVertex> dark = lines_of(plan_of(s));
    s.image.background = {1, 1, 1, 1};
    const std::vector<LineVertex> white = lines_of(plan_of(s));
    ASSERT_EQ(dark.size(), white.size());
    ASSERT_FALSE(white.empty());
    double brightest = 0;
    for (std::size_t i = 0; i < white.size(); ++i) {
        EXPECT_GE(1.05 / (luminance(white[i]) + 0.05), 3.0 - 1e-6);
        brightest = std::max(brightest, luminance(dark[i]));
        // The hue kept: each colour is the dark one's scaled.
        const double k = double(white[i].color[0]) / double(dark[i].color[0]);
        EXPECT_NEAR(double(white[i].color[1]), k * double(dark[i].color[1]), 1e-5);
        EXPECT_NEAR(double(white[i].color[2]), k * double(dark[i].color[2]), 1e-5);
    }
    EXPECT_GT(brightest, 0.5) << "on the dark background the lines are as drawn, bright";
}

TEST(FramePlan, TheLabelSizeFitsEveryRoomAcrossAndDown) {
    const Scenario::Overlays auto_size;
    // 2000 rows: 50 pixels by default; a room 1000 across for 10 characters
    // allows 149, but 30 down for two lines only 10.
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 2000, {{1000, 10, 30, 2}}).size, 10.0f);
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 2000, {{1000, 10, 0, 2}}).size, 50.0f);
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 2000, {{100, 10, 0, 1}}).size,
              14.0f);  // 100 / 6.69
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 2000, {{10, 10, 5, 3}}).size,
              9.0f);  // never below 9
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 200, {}).size,
              12.0f);  // never below 12 by default
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, false, 720, {}).halo_width, 1);
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, true, 720, {}).halo_width, 2);
    EXPECT_EQ(label_style(auto_size, {0, 0, 0, 1}, true, 2160, {}).halo_width, 6);
}

TEST(FramePlan, PlacedInALargerFrameMovesViewportsLabelsAndTheirClips) {
    const Plan plan = plan_of(two_keys());
    const Plan moved = placed_in(plan, 30, 40, plan.width + 100, plan.height + 90);
    ASSERT_EQ(moved.labels.size(), plan.labels.size());
    for (std::size_t i = 0; i < plan.labels.size(); ++i) {
        EXPECT_EQ(moved.viewports[i].rect,
                  (Rect{plan.viewports[i].rect.x + 30, plan.viewports[i].rect.y + 40,
                        plan.viewports[i].rect.width, plan.viewports[i].rect.height}));
        EXPECT_EQ(moved.labels[i].x, plan.labels[i].x + 30);
        EXPECT_EQ(moved.labels[i].y, plan.labels[i].y + 40);
        EXPECT_EQ(moved.labels[i].clip, moved.viewports[i].rect)
            << "the label is still cut to its viewport";
    }
}

// The long way turns through 360 - 45 = 315 degrees between keys 45 apart:
// its label counts along that turn, past 180 after half-way (where the angle
// between two orientations would wrap back to 123.75 at t = 0.75).
TEST(FramePlan, TheLongWaySlerpLabelCountsAlongTheWholeTurn) {
    Scenario s = two_keys();
    s.methods = {Method::Slerp};
    s.layout = Layout::Grid;  // one image: the t values across
    s.t = {0.25, 0.5, 0.75, 1.0};
    s.long_way = true;
    const Plan plan = plan_of(s);
    ASSERT_EQ(plan.labels.size(), 4u);
    EXPECT_EQ(plan.labels[0].text, "slerp  t=0.25\n78.8 of 315.0 deg");
    EXPECT_EQ(plan.labels[1].text, "slerp  t=0.50\n157.5 of 315.0 deg");
    EXPECT_EQ(plan.labels[2].text,
              "slerp  t=0.75\n236.2 of 315.0 deg");  // 236.25, printed to one place
    EXPECT_EQ(plan.labels[3].text, "slerp  t=1.00\n315.0 of 315.0 deg");
    s.long_way = false;
    // The short way's covered angle is measured from q(t): 33.7499... here.
    EXPECT_EQ(plan_of(s).labels[2].text, "slerp  t=0.75\n33.7 of 45.0 deg");
}

// A key written in another order (or kind) than the angle method's is
// re-read in the method's, and the label says so; keys in the method's own
// order, or in another representation, say nothing more.
TEST(FramePlan, AKeyReReadInAnotherOrderIsNamedInTheLabel) {
    Scenario s = two_keys("fixed:zyx:30,40,50", "fixed:xyz:90,45,90");
    s.methods = {Method::FixedLerp, Method::EulerLerp, Method::Slerp};
    s.layout = Layout::Row;
    Plan plan = plan_of(s);
    ASSERT_EQ(plan.labels.size(), 3u);
    EXPECT_EQ(plan.labels[0].text.substr(plan.labels[0].text.rfind('\n') + 1),
              "K0 fixed zyx -> xyz");
    EXPECT_EQ(plan.labels[1].text.substr(plan.labels[1].text.rfind('\n') + 1),
              "K0 fixed zyx -> euler xyz");
    EXPECT_EQ(std::count(plan.labels[2].text.begin(), plan.labels[2].text.end(), '\n'),
              1);  // slerp: quaternions
    s = two_keys("quat:1,0,0,0", "euler:zxz:10,20,30");
    s.methods = {Method::FixedLerp};
    s.layout = Layout::Row;
    plan = plan_of(s);
    EXPECT_EQ(plan.labels[0].text.substr(plan.labels[0].text.rfind('\n') + 1),
              "K1 euler zxz -> fixed xyz");
    s = two_keys();  // the chapter's keys, fixed xyz, as the method runs
    s.methods = {Method::FixedLerp};
    s.layout = Layout::Row;
    const std::string plain = plan_of(s).labels[0].text;
    EXPECT_EQ(std::count(plain.begin(), plain.end(), '\n'), 1) << plain;
}

// Labels that read on any background: the ink that contrasts more with it
// (WCAG 2 contrast ratio). On black and on white at least 12:1; over every
// grey in between at least 3.8:1: the worst is mid grey, where the two inks
// tie (sqrt of their own ratio); a halo behind the text is what will lift it.
TEST(FramePlan, LabelInksContrastWithTheBackground) {
    const auto luminance_of_linear = [](Color c) {
        return 0.2126 * double(c.r) + 0.7152 * double(c.g) + 0.0722 * double(c.b);
    };
    const auto contrast = [&](Color ink, Color background) {
        const double a = luminance_of_linear(ink), b = relative_luminance(background);
        return (std::max(a, b) + 0.05) / (std::min(a, b) + 0.05);
    };
    double worst = 100;
    for (int level = 0; level <= 255; ++level) {
        const float v = float(level) / 255.0f;
        const Color grey{v, v, v, 1};
        const LabelInks inks = label_inks(grey);
        worst = std::min(worst, contrast(inks.main, grey));
        if (level == 0 || level == 255) {
            EXPECT_GT(contrast(inks.main, grey), 12.0) << level;
        }
    }
    EXPECT_GT(worst, 3.8);
    // The default background keeps the light ink the labels always had; white takes the dark one.
    EXPECT_EQ(label_inks({0x20 / 255.0f, 0x24 / 255.0f, 0x2a / 255.0f, 1}).main.r, 0.92f);
    EXPECT_LT(label_inks({1, 1, 1, 1}).main.r, 0.05f);
    // And the plan's labels use it.
    Scenario white = two_keys();
    white.image.background = {1, 1, 1, 1};
    for (const TextRun& run : plan_of(white).labels)
        EXPECT_LT(run.color.r, 0.05f) << run.text;
    for (const TextRun& run : plan_of(two_keys()).labels)
        EXPECT_EQ(run.color.r, 0.92f) << run.text;
}

TEST(FramePlan, ClearColourIsTheLinearBackgroundOrTransparent) {
    Scenario s = two_keys();
    s.image.background = {0.5, 0.25, 1.0, 1.0};
    const Plan opaque = plan_of(s);
    EXPECT_EQ(opaque.clear, srgb_to_linear({0.5f, 0.25f, 1.0f, 1.0f}));
    EXPECT_NEAR(opaque.clear.r, 0.2140, 1e-4);  // IEC 61966-2-1
    s.image.transparent = true;
    EXPECT_EQ(plan_of(s).clear, (Color{0, 0, 0, 0}));
}

TEST(Shot, ImagesPerLayoutAndFrames) {
    Scenario s = two_keys();
    s.t = {0.1, 0.6, 0.9};
    auto row = Shot::create(s, empty_model());
    ASSERT_TRUE(row);
    EXPECT_FALSE(row->is_roundoff());
    ASSERT_EQ(row->image_count(), 3u);
    EXPECT_EQ(image_count(s), 3u);
    EXPECT_EQ(row->plan(1).viewports.front().t, 0.6);
    EXPECT_EQ(row->plan(2).viewports.back().t, 0.9);
    s.layout = Layout::Grid;
    auto grid = Shot::create(s, empty_model());
    ASSERT_TRUE(grid);
    ASSERT_EQ(grid->image_count(), 1u);
    EXPECT_EQ(grid->plan(0).viewports.size(), 3 * s.methods.size());
    EXPECT_TRUE(grid->report_lines().empty());
}

TEST(Shot, PlansAtAnotherSizeForTheViewer) {
    const Scenario s = two_keys();
    auto shot = Shot::create(s, empty_model());
    ASSERT_TRUE(shot);
    const Plan plan = shot->plan(0, 1600, 900);
    EXPECT_EQ(plan.width, 1600);
    EXPECT_EQ(plan.height, 900);
    EXPECT_EQ(plan.viewports.back().rect.x + plan.viewports.back().rect.width, 1600);
    EXPECT_EQ(plan.viewports.back().rect.height, 900);
}

TEST(Shot, TheObserverArcMovesWithTheFrame) {
    Scenario s = two_keys();
    s.frames = 3;
    s.t.clear();
    s.observer_arc = Scenario::ObserverArc{};
    auto shot = Shot::create(s, empty_model());
    ASSERT_TRUE(shot);
    ASSERT_EQ(shot->image_count(), 3u);
    const Plan first = shot->plan(0), last = shot->plan(2);
    EXPECT_NE(first.viewports[0].stages.world_to_eye, last.viewports[0].stages.world_to_eye);
    EXPECT_EQ(first.viewports[0].stages.world_to_eye,
              stage_matrices(frame_spec(s, 0), {}, Mat3::identity()).world_to_eye);
}

// A model of one vertex at `p`: radius_about_origin is |p|.
ModelRef model_reaching(model::Vec3f p) {
    model::Model m;
    m.primitives.emplace_back();
    m.primitives.back().positions = {model::Vec3f{0, 0, 0}, p};
    return share_model(std::move(m));
}

// Where a world point lands in a viewport's normalised device coordinates.
Vec3 ndc_of(const StageMatrices& st, Vec3 world) {
    const Vec4 c = st.eye_to_clip * (st.world_to_eye * Vec4{world.x, world.y, world.z, 1});
    return {c.x / c.w, c.y / c.w, c.z / c.w};
}

TEST(Framing, FitPutsTheModelsSphereAtNinetyPercentOfEachViewportsSmallerSide) {
    // The eye on +z at 5 looking at the origin; a model reaching 1 from it.
    Scenario s = two_keys();
    s.observer.eye = {0, 0, 5};
    s.observer.framing = Scenario::ObserverSettings::Framing::Fit;
    // The model's sphere alone: the overlays that turn with it (nose path
    // 1.3, local axes 1.25) would grow it (the next test).
    s.overlays.nose_path = false;
    s.overlays.local_axes = false;
    auto shot = Shot::create(s, model_reaching({0, 1, 0}));
    ASSERT_TRUE(shot);
    const double a = std::asin(1.0 / 5);  // the sphere's half angle from the eye
    // Points on the sphere's outline: along the tangent lines from the eye.
    const Vec3 right{5 * std::sin(a) * std::cos(a), 0, 5 - 5 * std::cos(a) * std::cos(a)};
    const Vec3 top{0, right.x, right.z};
    for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{256, 720}, std::pair{500, 500}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        s.image.width = w, s.image.height = h;
        s.layout = Layout::Single;
        s.methods = {Method::Slerp};
        auto single = Shot::create(s, model_reaching({0, 1, 0}));
        ASSERT_TRUE(single);
        const Plan plan = single->plan(0);
        const StageMatrices& st = plan.viewports.at(0).stages;
        const Vec3 r = ndc_of(st, right), t = ndc_of(st, top);
        // The smaller side spans the outline at 0.9; the other side is larger.
        if (w <= h) {
            EXPECT_NEAR(r.x, kFitShare, 1e-9);
            EXPECT_LE(t.y, kFitShare + 1e-9);  // equal in a square
        } else {
            EXPECT_NEAR(t.y, kFitShare, 1e-9);
            EXPECT_LT(r.x, kFitShare);  // the wider side
        }
    }
    // Fixed framing ignores the model: the scenario's 24 degrees across.
    s.observer.framing = Scenario::ObserverSettings::Framing::Fixed;
    auto fixed = Shot::create(s, model_reaching({0, 1, 0}));
    ASSERT_TRUE(fixed);
    const StageMatrices st = fixed->plan(0).viewports.at(0).stages;
    const Vec3 edge{std::tan(to_radians(12.0)) * 5, 0,
                    0};  // 12 degrees off the axis, at the origin's depth
    EXPECT_NEAR(ndc_of(st, edge).x, 1, 1e-9);
}

TEST(Framing, FitHoldsTheNosePathAndTheLocalAxesThatTurnWithTheModel) {
    // A model reaching 1; its nose path is drawn at 1.3 and its axes reach
    // 1.25: fitted to the model alone, a tall cell cut them off.
    Scenario s = two_keys();
    s.observer.eye = {0, 0, 5};
    s.layout = Layout::Single;
    s.methods = {Method::Slerp};
    s.image.width = 256, s.image.height = 720;
    const auto fitted_to = [&](bool nose_path, bool local_axes) {
        s.overlays.nose_path = nose_path;
        s.overlays.local_axes = local_axes;
        auto shot = Shot::create(s, model_reaching({0, 1, 0}));
        EXPECT_TRUE(shot);
        return shot->plan(0).viewports.at(0).stages;
    };
    // Where the outline of a sphere of radius `r` about the origin lands across the cell.
    const auto outline_x = [](const StageMatrices& st, double r) {
        const double a = std::asin(r / 5);
        return ndc_of(st, {5 * std::sin(a) * std::cos(a), 0, 5 - 5 * std::cos(a) * std::cos(a)}).x;
    };
    EXPECT_NEAR(outline_x(fitted_to(false, false), 1.0), kFitShare, 1e-9);
    EXPECT_NEAR(outline_x(fitted_to(true, false), 1.3), kFitShare, 1e-9);
    EXPECT_NEAR(outline_x(fitted_to(false, true), 1.25), kFitShare, 1e-9);
    EXPECT_NEAR(outline_x(fitted_to(true, true), 1.3), kFitShare, 1e-9);
}

TEST(Framing, TheSphereIsAboutTheOriginAndOffAxisCentresAreCovered) {
    // The COI off the origin: the sphere (about the origin) sits off the
    // view axis; the angle covers the angle to it plus its half angle.
    const Observer o{{0, 0, 5}, {1, 0, 0}, UpHint{}};
    const auto angle = angle_framing_sphere(o, {0, 0, 0}, 1);
    ASSERT_TRUE(angle);
    const double off_axis = std::acos(5 / std::sqrt(26.0));
    const double want = 2 * std::atan(std::tan(off_axis + std::asin(1.0 / 5)) / kFitShare);
    EXPECT_NEAR(angle->value, want, 1e-12);
    // The eye inside the sphere, a zero radius, or an angle past 170 degrees: fixed instead.
    EXPECT_FALSE(angle_framing_sphere(o, {0, 0, 0}, 6));
    EXPECT_FALSE(angle_framing_sphere(o, {0, 0, 0}, 0));
    EXPECT_FALSE(angle_framing_sphere({{0, 0, 5}, {0, 0, 6}, UpHint{}}, {0, 0, 0}, 1));
    // The model's radius about the origin, not about its bounds' centre.
    model::Model m;
    m.primitives.emplace_back();
    m.primitives.back().positions = {model::Vec3f{3, 4, 0}, model::Vec3f{-1, 0, 0}};
    EXPECT_DOUBLE_EQ(radius_about_origin(m), 5);
    EXPECT_DOUBLE_EQ(radius_about_origin(model::Model{}), 0);
}

TEST(Shot, RefusesAnIncompleteScenarioAndNoModel) {
    EXPECT_FALSE(Shot::create(Scenario{}, empty_model()));
    EXPECT_FALSE(Shot::create(two_keys(), ModelRef{}));
}

TEST(ModelRef, IdsAreNeverReused) {
    const ModelRef a = share_model(model::Model{}), b = share_model(model::Model{});
    EXPECT_NE(a.id, b.id);
    EXPECT_NE(a.id, 0u);
}

}  // namespace
}  // namespace attitude::scene
