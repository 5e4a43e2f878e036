// The viewer with a keyframe sequence (issue 15): n keys with their times,
// the timeline's edits (add at t, delete, move in time) and their refusals,
// edits that keep the sequence's ends and from/to together, curves on and
// off, readouts and plots over the whole sequence with the keys marked, and
// playback at the sequence's own duration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/orientation_spec.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

const std::string kPresets = std::string(ATTITUDE_DATA_DIR) + "/scenarios";

ViewerState loop() {
    ViewerState state;
    EXPECT_TRUE(state.open_preset("sequence-loop", kPresets));
    return state;
}

TEST(SequenceEditing, APresetsKeysAreTheViewersKeys) {
    const ViewerState state = loop();
    ASSERT_TRUE(state.is_sequence());
    ASSERT_EQ(state.key_count(), 4);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(state.key_time(k), double(k));
        EXPECT_EQ(to_spec(state.key(k)),
                  to_spec(state.scenario().keys.sequence[std::size_t(k)].key));
    }
    // t = 0.5 of a three-second sequence.
    EXPECT_EQ(state.current_time(), 1.5);
    // Played at its own duration: three seconds a pass at speed 1.
    EXPECT_EQ(state.playback().seconds_per_pass(), 3.0);
    // The default two-key state keeps its four seconds.
    EXPECT_EQ(ViewerState{}.playback().seconds_per_pass(), Playback::kDefaultSecondsPerPass);
}

TEST(SequenceEditing, EditingAKeyKeepsTheEndsAndFromToTogether) {
    ViewerState state = loop();
    ASSERT_TRUE(state.set_key(3, key_from_spec("axis:0,0,1:40")));
    EXPECT_EQ(to_spec(state.key(3)), "axis:0,0,1:40");
    EXPECT_EQ(to_spec(*state.scenario().keys.to), "axis:0,0,1:40");
    ASSERT_TRUE(state.set_key(1, key_from_spec("quat:0,1,0,0")));
    EXPECT_EQ(to_spec(state.key(1)), "quat:0,1,0,0");
    EXPECT_EQ(state.editor_representation(1), Representation::Quaternion);
    EXPECT_EQ(state.key_time(1), 1.0);  // the time stays
    // The exported file carries the edited sequence.
    const Scenario out = state.exported_scenario();
    ASSERT_EQ(out.keys.sequence.size(), 4u);
    EXPECT_EQ(to_spec(out.keys.sequence[1].key), "quat:0,1,0,0");
    auto back = parse_scenario(to_json(out), "exported.json", "");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(*back == out);
}

TEST(SequenceEditing, AddKeyAtTPutsTheSelectedMethodsResultThere) {
    ViewerState state = loop();
    state.playback().set_t(0.25);  // time 0.75, in segment 0
    const Interpolated expected =
        state.sequence().value({Curve::Piecewise, state.selected_method()}, 0.75);
    ASSERT_TRUE(state.add_key_at_t());
    ASSERT_EQ(state.key_count(), 5);
    EXPECT_EQ(state.key_time(1), 0.75);
    EXPECT_EQ(state.selected_key(), 1);
    EXPECT_LT(rotation_angle_between(state.key(1).quat(), expected.quat).value, 1e-12);
    // Written in the form of the key before it (fixed xyz here).
    EXPECT_EQ(state.key(1).representation(), Representation::Fixed);
    EXPECT_EQ(state.key_time(2), 1.0);
    // On a key's own time: refused, nothing changes.
    state.playback().set_t(0.0);
    EXPECT_FALSE(state.add_key_at_t());
    EXPECT_EQ(state.key_count(), 5);
    EXPECT_EQ(state.message().text, "add key: K0 is already at time 0; move t first");
}

TEST(SequenceEditing, TwoKeysBecomeASequenceWhenAKeyIsAdded) {
    ViewerState state;
    ASSERT_FALSE(state.is_sequence());
    state.playback().set_t(0.4);
    ASSERT_TRUE(state.add_key_at_t());
    ASSERT_TRUE(state.is_sequence());
    ASSERT_EQ(state.key_count(), 3);
    EXPECT_EQ(state.key_time(0), 0.0);
    EXPECT_EQ(state.key_time(1), 0.4);
    EXPECT_EQ(state.key_time(2), 1.0);
    EXPECT_EQ(to_spec(state.key(0)), to_spec(*ViewerState{}.scenario().keys.from));
    EXPECT_EQ(to_spec(state.key(2)), to_spec(*ViewerState{}.scenario().keys.to));
}

TEST(SequenceEditing, DeleteKeepsAtLeastTwoKeys) {
    ViewerState state = loop();
    ASSERT_TRUE(state.delete_key(1));
    ASSERT_TRUE(state.delete_key(1));
    ASSERT_EQ(state.key_count(), 2);
    EXPECT_EQ(state.key_time(1), 3.0);
    EXPECT_FALSE(state.delete_key(0));
    EXPECT_EQ(state.message().text, "delete key: a sequence keeps at least two keys");
    EXPECT_EQ(state.key_count(), 2);
}

TEST(SequenceEditing, MovingAKeyInTimeStaysBetweenItsNeighbours) {
    ViewerState state = loop();
    ASSERT_TRUE(state.set_key_time(1, 0.4));
    EXPECT_EQ(state.key_time(1), 0.4);
    EXPECT_EQ(state.scenario().keys.sequence[1].time, 0.4);
    EXPECT_FALSE(state.set_key_time(1, 2.0));
    EXPECT_EQ(state.message().text, "K1 time: 2 is not before K2's 2");
    EXPECT_FALSE(state.set_key_time(2, 0.4));
    EXPECT_EQ(state.message().text, "K2 time: 0.4 is not after K1's 0.4");
    EXPECT_FALSE(state.set_key_time(1, std::nan("")));
    EXPECT_EQ(state.message().text, "K1 time: not a finite number");
    EXPECT_EQ(state.key_time(1), 0.4);
    // The last key later: a longer sequence, played at its length.
    ASSERT_TRUE(state.set_key_time(3, 6.0));
    EXPECT_EQ(state.playback().seconds_per_pass(), 6.0);
}

TEST(SequenceEditing, SwapReversesTheOrientationsAndKeepsTheTimes) {
    ViewerState state = loop();
    ASSERT_TRUE(state.set_key(1, key_from_spec("axis:1,0,0:10")));
    state.swap_keys();
    EXPECT_EQ(to_spec(state.key(2)), "axis:1,0,0:10");
    EXPECT_EQ(state.key_time(2), 2.0);
    EXPECT_EQ(state.editor_representation(2), Representation::AxisAngle);
}

TEST(SequenceEditing, CurvesTurnOnAndOffInTheirOrder) {
    ViewerState state = loop();
    EXPECT_TRUE(state.curve_enabled(Curve::Squad));
    state.set_curve_enabled(Curve::Squad, false);
    EXPECT_FALSE(state.curve_enabled(Curve::Squad));
    state.set_curve_enabled(Curve::FixedCatmullRom, true);
    state.set_curve_enabled(Curve::Squad, true);
    EXPECT_EQ(state.scenario().curves,
              (std::vector<Curve>{Curve::BezierSlerp, Curve::Squad, Curve::RotationSpline,
                                  Curve::FixedCatmullRom}));
    state.set_curve_enabled(Curve::GltfCubicSpline, true);  // needs a file's tangents: not offered
    EXPECT_FALSE(state.curve_enabled(Curve::GltfCubicSpline));
    // Cells: the methods', then the curves'.
    const auto cells = state.viewport_cells();
    ASSERT_EQ(cells.size(), 5u);
    EXPECT_FALSE(cells[0].curve);
    EXPECT_EQ(cells[1].curve, Curve::BezierSlerp);
    EXPECT_EQ(cells[4].curve, Curve::FixedCatmullRom);
}

TEST(SequenceEditing, ReadoutsGiveEachCurveItsSegmentAndSpeed) {
    ViewerState state = loop();
    const auto readouts = state.readouts();
    ASSERT_EQ(readouts.size(), 4u);  // slerp, bezier-slerp, squad, rotation-spline
    EXPECT_FALSE(readouts[0].curve);
    EXPECT_EQ(readouts[0].segment, 1u);
    EXPECT_NEAR(readouts[0].angular_speed_deg, 120.0,
                1e-9);  // piecewise slerp, K1 to K2 in one second
    EXPECT_EQ(readouts[0].degrees_from_slerp, 0.0);
    EXPECT_EQ(readouts[2].curve, Curve::Squad);
    const Sequence seq = state.sequence();
    EXPECT_NEAR(
        readouts[2].angular_speed_deg,
        Degrees(Radians(length(seq.sample({Curve::Squad, Method::Slerp}, 1.5).angular_velocity)))
            .value,
        1e-9);
    EXPECT_GT(readouts[2].degrees_from_slerp, 1.0);
}

TEST(SequenceEditing, PlotsMarkTheKeysAndShowSlerpsJumpAndSquadsContinuity) {
    const ViewerState state = loop();
    const auto plots = state.plots(301);
    ASSERT_EQ(plots.size(), 4u);
    for (const MethodPlot& p : plots) {
        ASSERT_EQ(p.key_t.size(), 4u);
        EXPECT_DOUBLE_EQ(p.key_t[1], 1.0 / 3.0);
        EXPECT_EQ(p.key_t.back(), 1.0);
    }
    // 300 intervals of 0.01 s: 100 per segment, so no interval straddles a key.
    const auto speed_near = [](const MethodPlot& p, double t) {
        std::size_t best = 0;
        for (std::size_t i = 0; i < p.speed_t.size(); ++i)
            if (std::fabs(p.speed_t[i] - t) < std::fabs(p.speed_t[best] - t)) best = i;
        return p.angular_speed_deg[best];
    };
    const MethodPlot& slerp = plots[0];
    const MethodPlot& squad = plots[2];
    const double before = 1.0 / 3.0 - 0.5 / 300, after = 1.0 / 3.0 + 0.5 / 300;
    EXPECT_NEAR(speed_near(slerp, before), 90.0, 1e-6);  // degrees per second of the keys' time
    EXPECT_NEAR(speed_near(slerp, after), 120.0, 1e-6);  // the jump at K1
    // Squad is C1 at K1: each side's speed, carried linearly to the key from
    // its two nearest intervals, meets the other's (slerp's sides do not).
    const double step = 1.0 / 300;
    const auto at_key = [&](const MethodPlot& p) {
        const double left = 1.5 * speed_near(p, before) - 0.5 * speed_near(p, before - step);
        const double right = 1.5 * speed_near(p, after) - 0.5 * speed_near(p, after + step);
        return right - left;
    };
    EXPECT_LT(std::fabs(at_key(squad)), 0.5) << at_key(squad);  // measured 0.07: the speed curves
    EXPECT_NEAR(at_key(slerp), 30.0, 1e-6);
}

TEST(SequenceEditing, PickingOnACurvesViewportNamesTheCurve) {
    ViewerState state = loop();
    state.set_frame_size(1200, 400);
    const auto cells = state.viewport_cells();
    ASSERT_EQ(cells.size(), 4u);
    const Rect& squad = cells[2].rect;
    ASSERT_EQ(cells[2].curve, Curve::Squad);
    // The origin of object space is at the centre of the aircraft: pick there.
    const Mat3 m =
        state.sequence().value({Curve::Squad, Method::Slerp}, state.current_time()).matrix;
    const StageMatrices st = state.stages_for(squad, m);
    const Vec3 vertex{0, 0, 0};
    const PipelinePoint p = run_pipeline(st, {squad.width, squad.height}, vertex);
    ASSERT_TRUE(p.screen);
    const std::vector<Vec3> vertices{vertex};
    const auto picked = state.pick(vertices, {}, squad.x + p.screen->x, squad.y + p.screen->y);
    ASSERT_TRUE(picked);
    EXPECT_EQ(picked->curve, Curve::Squad);
}

TEST(SequenceEditing, GimbalRingsFollowTheSegmentShown) {
    ViewerState state = loop();
    state.playback().set_t(0.5);  // time 1.5: halfway from K1 (0, 90, 0) to K2 (-90, 0, 0)
    const GimbalRings rings = state.current_gimbal_rings();
    const GimbalRings expected = gimbal_rings(fixed_lerp(
        state.key(1).fixed(AxisOrder::xyz()), state.key(2).fixed(AxisOrder::xyz()), 0.5));
    EXPECT_EQ(rings.near_lock, expected.near_lock);
    ASSERT_EQ(rings.rings[0].points.size(), expected.rings[0].points.size());
    for (std::size_t i = 0; i < rings.rings[0].points.size(); ++i)
        EXPECT_LT(length(rings.rings[0].points[i] - expected.rings[0].points[i]), 1e-12);
}

}  // namespace
}  // namespace attitude::viewer
