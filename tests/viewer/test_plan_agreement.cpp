// What the viewer picks through, and shows in its pipeline panel, is the
// frame plan's own layout and stages: scene::Shot of the exported scenario,
// which is also what the window draws. No device is opened.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "core/orientation_spec.hpp"
#include "scene/shot.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

scene::ModelRef aircraft() {
    static const scene::ModelRef model = [] {
        auto m = scene::load_scenario_model(Scenario{}, ATTITUDE_DATA_DIR);
        EXPECT_TRUE(m) << m.error().message;
        return scene::share_model(std::move(m).value());
    }();
    return model;
}

scene::Plan plan_of(const ViewerState& state) {
    auto shot = scene::Shot::create(state.exported_scenario(), aircraft());
    EXPECT_TRUE(shot) << shot.error().message;
    EXPECT_EQ(shot->image_count(), 1u);
    return shot->plan(0);
}

void expect_same_frame(const ViewerState& state) {
    const scene::Plan plan = plan_of(state);
    EXPECT_EQ(plan.width, state.frame_width());
    EXPECT_EQ(plan.height, state.frame_height());
    const auto cells = state.viewport_cells();
    ASSERT_EQ(plan.viewports.size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const scene::ViewportPlan& vp = plan.viewports[i];
        EXPECT_EQ(cells[i].rect, vp.rect) << i;
        EXPECT_EQ(vp.curve, cells[i].curve) << i;
        if (!cells[i].curve) {
            EXPECT_EQ(vp.method, cells[i].method) << i;
        }
        EXPECT_EQ(vp.t, state.t()) << i;
        const SequenceMethod shown = cells[i].curve
                                         ? SequenceMethod{*cells[i].curve, Method::Slerp}
                                         : SequenceMethod{Curve::Piecewise, cells[i].method};
        const Mat3 m = state.sequence().value(shown, state.current_time()).matrix;
        if (!state.is_sequence() && !cells[i].curve) {  // two keys: the two-key method itself
            EXPECT_EQ(m, interpolate(cells[i].method, state.key(0), state.key(1), state.t(),
                                     state.options())
                             .matrix);
        }
        const StageMatrices ours = state.stages_for(cells[i].rect, m);
        EXPECT_EQ(ours.object_to_world, vp.stages.object_to_world);
        EXPECT_EQ(ours.world_to_eye, vp.stages.world_to_eye);
        EXPECT_EQ(ours.eye_to_clip, vp.stages.eye_to_clip);
    }
}

TEST(PlanAgreement, TheDefaultRow) {
    ViewerState state;
    state.set_model_radius(
        aircraft().radius_about_origin);  // as the viewer's model load does (fit framing)
    state.set_frame_size(1283, 611);      // not divisible by five
    state.playback().set_t(0.37);
    expect_same_frame(state);
}

TEST(PlanAgreement, AfterNavigationAndEditing) {
    ViewerState state;
    state.set_model_radius(
        aircraft().radius_about_origin);  // as the viewer's model load does (fit framing)
    ASSERT_TRUE(state.set_method_enabled(Method::EulerLerp, true));
    state.orbit(-120, 40, 300, 500);
    state.pan(15, 9, 300, 500);
    state.zoom(-2);
    ASSERT_TRUE(state.set_observer(state.scenario().observer.eye, {0.1, 0.2, 0.3}, {0.2, 1, 0}));
    state.playback().set_t(0.9);
    expect_same_frame(state);
}

TEST(PlanAgreement, OneMethodIsASingleViewport) {
    ViewerState state;
    state.set_model_radius(
        aircraft().radius_about_origin);  // as the viewer's model load does (fit framing)
    for (Method m :
         {Method::MatrixLerp, Method::FixedLerp, Method::AxisAngleLerp, Method::ExpMapLerp})
        ASSERT_TRUE(state.set_method_enabled(m, false));
    state.set_frame_size(800, 600);
    const auto cells = state.viewport_cells();
    ASSERT_EQ(cells.size(), 1u);
    // A row of one: the whole frame either way.
    EXPECT_EQ(cells[0].rect, (Rect{0, 0, 800, 600}));
    expect_same_frame(state);
}

TEST(PlanAgreement, FitFramingUsesTheModelsRadiusAsThePlanDoes) {
    Scenario s = ViewerState().scenario();
    s.observer.framing = Scenario::ObserverSettings::Framing::Fit;
    auto made = ViewerState::from_scenario(s);
    ASSERT_TRUE(made) << made.error().message;
    ViewerState state = std::move(made).value();
    state.set_frame_size(1283, 611);
    // Without the model's radius the viewer would pick and draw rings
    // through the fixed angle while the frame is drawn fitted.
    const auto cells = state.viewport_cells();
    ASSERT_FALSE(cells.empty());
    EXPECT_NE(state.stages_for(cells[0].rect, Mat3::identity()).eye_to_clip,
              plan_of(state).viewports[0].stages.eye_to_clip);
    state.set_model_radius(aircraft().radius_about_origin);
    expect_same_frame(state);
}

TEST(PlanAgreement, TheObserverPanelsFitSwitchIsTheScenariosFraming) {
    ViewerState state;
    state.set_model_radius(aircraft().radius_about_origin);
    state.set_framing(Scenario::ObserverSettings::Framing::Fit);
    EXPECT_EQ(state.exported_scenario().observer.framing, Scenario::ObserverSettings::Framing::Fit);
    EXPECT_NE(state.exported_json().find(R"("framing": "fit")"), std::string::npos);
    expect_same_frame(state);
    state.set_framing(Scenario::ObserverSettings::Framing::Fixed);
    EXPECT_NE(state.exported_json().find(R"("framing": "fixed")"), std::string::npos);
    expect_same_frame(state);
}

// Fitted, the size is the same at any distance: the wheel first fixes the
// angle fit gave (the picture does not move), then zooms. In a row (the
// fitted side is the cell's, as the viewer's) and in one wide viewport (fit
// spans its height, the fixed angle its width).
TEST(PlanAgreement, TheWheelOnAFittedViewFixesTheAngleItShowsThenZooms) {
    for (const bool single : {false, true}) {
        SCOPED_TRACE(single ? "one wide viewport" : "a row");
        ViewerState state;
        state.set_model_radius(aircraft().radius_about_origin);
        if (single) {
            for (Method m :
                 {Method::MatrixLerp, Method::FixedLerp, Method::AxisAngleLerp, Method::ExpMapLerp})
                ASSERT_TRUE(state.set_method_enabled(m, false));
        }
        state.set_frame_size(single ? 1200 : 1283, single ? 400 : 611);
        ASSERT_EQ(state.scenario().observer.framing, Scenario::ObserverSettings::Framing::Fit);
        const Rect cell = state.viewport_cells().front().rect;
        const Mat4 fitted = state.stages_for(cell, Mat3::identity()).eye_to_clip;
        const double distance =
            length(state.scenario().observer.eye - state.scenario().observer.coi);
        state.zoom(0);
        EXPECT_EQ(state.scenario().observer.framing, Scenario::ObserverSettings::Framing::Fixed);
        // The same projection, up to the scalar the chapter's form puts in
        // w (tan of the half angle along the side it spans): the same image.
        const Mat4 fixed = state.stages_for(cell, Mat3::identity()).eye_to_clip;
        const double k = fitted(3, 2) / fixed(3, 2);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(k * fixed(r, c), fitted(r, c), 1e-12) << r << "," << c;
        state.zoom(3);
        EXPECT_NEAR(length(state.scenario().observer.eye - state.scenario().observer.coi),
                    distance * 0.729, 1e-9);
        expect_same_frame(state);
    }
}

// A pan on a fitted view fixes the angle shown too (fitted, the angle would
// widen as the model left the view axis and the model would lag the mouse):
// the COI (the origin here) moves with the mouse, pixel for pixel.
TEST(PlanAgreement, APanOnAFittedViewMovesTheModelWithTheMouse) {
    ViewerState state;
    state.set_model_radius(aircraft().radius_about_origin);
    state.set_frame_size(1283, 611);
    const Rect cell = state.viewport_cells().front().rect;
    const auto screen_x_of_origin = [&] {
        const StageMatrices st = state.stages_for(cell, Mat3::identity());
        const Vec4 c = st.eye_to_clip * (st.world_to_eye * Vec4{0, 0, 0, 1});
        return (c.x / c.w + 1) / 2 * cell.width;
    };
    const double before = screen_x_of_origin();
    state.pan(40, 0, cell.width, cell.height);
    EXPECT_EQ(state.scenario().observer.framing, Scenario::ObserverSettings::Framing::Fixed);
    EXPECT_NEAR(screen_x_of_origin() - before, 40, 1e-6);
    expect_same_frame(state);
}

TEST(PlanAgreement, EveryPreset) {
    for (const std::string& name : preset_names()) {
        ViewerState state;
        ASSERT_TRUE(state.open_preset(name, std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
        if (state.roundoff_active()) continue;  // not an interpolation frame
        state.set_model_radius(aircraft().radius_about_origin);
        state.playback().set_t(0.6);
        SCOPED_TRACE(name);
        expect_same_frame(state);
    }
}

// The whole aircraft is inside each cell, for every preset, at the window
// shapes people use (the default, wide and low, square) and over t: the row
// the viewer makes of a grid preset must not crop the model (gimbal-lock was
// authored with a 26-degree vertical angle for its wide grid cells).
TEST(PlanAgreement, EveryPresetShowsTheWholeAircraftInEachCell) {
    std::vector<Vec3> vertices;
    for (const auto& p : aircraft().model->primitives)
        for (const auto& v : p.positions)
            vertices.push_back({double(v.x), double(v.y), double(v.z)});
    ASSERT_FALSE(vertices.empty());
    for (const std::string& name : preset_names()) {
        ViewerState state;
        ASSERT_TRUE(state.open_preset(name, std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
        if (state.roundoff_active()) continue;  // not an interpolation frame
        state.set_model_radius(aircraft().radius_about_origin);
        ASSERT_EQ(state.scenario().model.path, kBuiltinAircraft) << name;
        for (const auto& [width, height] : {std::pair{1500, 860}, std::pair{1600, 300},
                                            std::pair{900, 900}, std::pair{1280, 720}}) {
            state.set_frame_size(width, height);
            for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
                state.playback().set_t(t);
                for (const scene::ViewportPlan& vp : plan_of(state).viewports) {
                    SCOPED_TRACE(name + " " + std::to_string(width) + "x" + std::to_string(height) +
                                 " t=" + std::to_string(t) + " " +
                                 std::string(vp.curve
                                                 ? sequence_method_id({*vp.curve, Method::Slerp})
                                                 : method_id(*vp.method)));
                    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
                    bool all_inside = true;
                    for (const Vec3& v : vertices) {
                        const PipelinePoint p =
                            run_pipeline(vp.stages, {vp.rect.width, vp.rect.height}, v);
                        if (!p.inside || !p.screen) {
                            all_inside = false;
                            continue;
                        }
                        x0 = std::min(x0, p.screen->x), x1 = std::max(x1, p.screen->x);
                        y0 = std::min(y0, p.screen->y), y1 = std::max(y1, p.screen->y);
                    }
                    EXPECT_TRUE(all_inside) << "a vertex is outside the view volume";
                    EXPECT_GE(x0, 0);
                    EXPECT_GE(y0, 0);
                    EXPECT_LE(x1, vp.rect.width);
                    EXPECT_LE(y1, vp.rect.height);
                    if (::testing::Test::HasFailure()) return;  // one cell's report is enough
                }
            }
        }
    }
}

}  // namespace
}  // namespace attitude::viewer
