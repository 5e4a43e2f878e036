// The viewer lays out and projects its frame exactly as the frame code draws
// the exported scenario (render::frame_spec, plan_viewports, stage_matrices).
// No device is opened.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "core/orientation_spec.hpp"
#include "render/frame.hpp"
#include "render/scenario_frame.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

void expect_same_frame(const ViewerState& state) {
    const Scenario exported = state.exported_scenario();
    ASSERT_EQ(render::frame_count(exported), 1u);
    const render::FrameSpec spec = render::frame_spec(exported, 0);
    EXPECT_EQ(spec.ts, std::vector<double>{state.t()});
    const auto plans = render::plan_viewports(spec);
    const auto cells = state.viewport_cells();
    ASSERT_EQ(plans.size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const render::Rect& r = plans[i].rect;
        EXPECT_EQ(cells[i].rect, (PixelRect{r.x, r.y, r.width, r.height})) << i;
        EXPECT_EQ(cells[i].method, plans[i].method);
        const Mat3 m =
            interpolate(cells[i].method, state.key(0), state.key(1), state.t(), state.options())
                .matrix;
        const StageMatrices ours = stage_matrices_for(exported, cells[i].rect, m);
        const StageMatrices theirs = render::stage_matrices(spec, r, m);
        EXPECT_EQ(ours.object_to_world, theirs.object_to_world);
        EXPECT_EQ(ours.world_to_eye, theirs.world_to_eye);
        EXPECT_EQ(ours.eye_to_clip, theirs.eye_to_clip);
    }
}

TEST(FrameAgreement, TheDefaultRow) {
    ViewerState state;
    state.set_frame_size(1283, 611);  // not divisible by five
    state.playback().set_t(0.37);
    expect_same_frame(state);
}

TEST(FrameAgreement, AfterNavigationAndEditing) {
    ViewerState state;
    ASSERT_TRUE(state.set_method_enabled(Method::EulerLerp, true));
    state.orbit(-120, 40, 300, 500);
    state.pan(15, 9, 300, 500);
    state.zoom(-2);
    ASSERT_TRUE(state.set_observer(state.scenario().observer.eye, {0.1, 0.2, 0.3}, {0.2, 1, 0}));
    state.playback().set_t(0.9);
    expect_same_frame(state);
}

TEST(FrameAgreement, EveryPreset) {
    for (const std::string& name : preset_names()) {
        ViewerState state;
        ASSERT_TRUE(state.open_preset(name, std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
        if (state.roundoff_active()) continue;  // not an interpolation frame
        state.playback().set_t(0.6);
        SCOPED_TRACE(name);
        expect_same_frame(state);
    }
}

// The whole aircraft is inside each cell, for every preset, at the window
// shapes people use (the default, wide and low, square) and over t: the row
// the viewer makes of a grid preset must not crop the model (gimbal-lock was
// authored with a 26-degree vertical angle for its wide grid cells).
TEST(FrameAgreement, EveryPresetShowsTheWholeAircraftInEachCell) {
    for (const std::string& name : preset_names()) {
        ViewerState state;
        ASSERT_TRUE(state.open_preset(name, std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
        if (state.roundoff_active()) continue;  // not an interpolation frame
        auto model = render::load_scenario_model(state.scenario(), ATTITUDE_DATA_DIR);
        ASSERT_TRUE(model) << name;
        std::vector<Vec3> vertices;
        for (const auto& p : model->primitives)
            for (const auto& v : p.positions) vertices.push_back({double(v.x), double(v.y), double(v.z)});
        ASSERT_FALSE(vertices.empty());
        for (const auto& [width, height] :
             {std::pair{1500, 860}, std::pair{1600, 300}, std::pair{900, 900}, std::pair{1280, 720}}) {
            state.set_frame_size(width, height);
            for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
                state.playback().set_t(t);
                const Scenario exported = state.exported_scenario();
                for (const auto& cell : state.viewport_cells()) {
                    SCOPED_TRACE(name + " " + std::to_string(width) + "x" + std::to_string(height) +
                                 " t=" + std::to_string(t) + " " + std::string(method_id(cell.method)));
                    const Mat3 m =
                        interpolate(cell.method, state.key(0), state.key(1), t, state.options()).matrix;
                    const StageMatrices stages = stage_matrices_for(exported, cell.rect, m);
                    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
                    bool all_inside = true;
                    for (const Vec3& v : vertices) {
                        const PipelinePoint p =
                            run_pipeline(stages, {cell.rect.width, cell.rect.height}, v);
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
                    EXPECT_LE(x1, cell.rect.width);
                    EXPECT_LE(y1, cell.rect.height);
                    if (::testing::Test::HasFailure()) return;  // one cell's report is enough
                }
            }
        }
    }
}

}  // namespace
}  // namespace attitude::viewer
