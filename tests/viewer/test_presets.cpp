// The preset menu and the round-off experiment.
#include <gtest/gtest.h>

#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

const std::string kPresets = std::string(ATTITUDE_DATA_DIR) + "/scenarios";

TEST(Presets, EveryPresetHasAGuideAndOpens) {
    for (const std::string& name : preset_names()) {
        const PresetGuide* guide = find_preset_guide(name);
        ASSERT_NE(guide, nullptr) << name;
        EXPECT_GT(guide->what_to_look_for.size(), 200u) << name;
        EXPECT_FALSE(guide->title.empty());
        ViewerState state;
        ASSERT_TRUE(state.open_preset(name, kPresets)) << name;
        EXPECT_EQ(state.preset_name(), name);
        EXPECT_EQ(state.roundoff_active(), guide->is_roundoff) << name;
        EXPECT_EQ(state.exported_scenario().name, name);
    }
    ASSERT_EQ(preset_guides().size(), preset_names().size());
    for (std::size_t i = 0; i < preset_names().size(); ++i)
        EXPECT_EQ(preset_guides()[i].name, preset_names()[i]);
    const PresetGuide* moon = find_preset_guide(kRoundoffPresetName);
    ASSERT_NE(moon, nullptr);
    EXPECT_TRUE(moon->is_roundoff);
    EXPECT_EQ(find_preset_guide("no-such-preset"), nullptr);
}

TEST(Presets, AnUnknownPresetChangesNothing) {
    ViewerState state;
    const Scenario before = state.scenario();
    EXPECT_FALSE(state.open_preset("no-such-preset", kPresets));
    EXPECT_EQ(state.scenario(), before);
    EXPECT_EQ(state.message().level, Message::Level::Error);
}

TEST(Presets, GimbalLockOpensAtItsFirstTAndResetsToIt) {
    ViewerState state;
    ASSERT_TRUE(state.open_preset("gimbal-lock", kPresets));
    EXPECT_EQ(state.t(), 0);                          // its t list starts at 0
    EXPECT_EQ(state.scenario().layout, Layout::Row);  // a grid is shown as a row at one t
    state.playback().set_t(0.7);
    ASSERT_TRUE(state.set_key(0, key_from_spec("quat:1,0,0,0")));
    state.reset();
    EXPECT_EQ(state.t(), 0);
    EXPECT_EQ(state.key(0).representation(), Representation::Fixed);
}

TEST(Presets, TheUpVectorFlipFollowsItsArcOverT) {
    ViewerState state;
    ASSERT_TRUE(state.open_preset("up-vector-flip", kPresets));
    auto file = load_preset("up-vector-flip", kPresets);
    ASSERT_TRUE(file);
    ASSERT_TRUE(state.observer_on_arc());
    const std::vector<double> ts = t_values(*file);
    ASSERT_GT(ts.size(), 4u);
    for (std::size_t frame = 0; frame < ts.size(); ++frame) {
        state.playback().set_t(ts[frame]);
        const Vec3 expected = observer_for_frame(*file, frame).eye;
        EXPECT_NEAR(length(state.current_observer().eye - expected), 0, 1e-12) << frame;
        const Scenario exported = state.exported_scenario();
        EXPECT_FALSE(exported.observer_arc);
        EXPECT_EQ(exported.observer.eye, state.current_observer().eye);
    }
    // Navigating takes the camera off the arc where it is; reset_view puts it back.
    state.playback().set_t(ts[3]);
    const Vec3 here = state.current_observer().eye;
    state.zoom(0);
    EXPECT_FALSE(state.observer_on_arc());
    EXPECT_EQ(state.scenario().observer.eye, here);
    state.playback().set_t(ts[1]);
    EXPECT_EQ(state.current_observer().eye, here);
    state.reset_view();
    EXPECT_TRUE(state.observer_on_arc());
}

TEST(Presets, TheMoonExperimentShowsWhereRoundOffAccumulates) {
    OrbitSetup setup;
    setup.frames = 36000;
    setup.sample_every = 3600;
    const RoundoffExperiment e = run_roundoff_experiment(setup);
    ASSERT_EQ(e.series.size(), 8u);
    const auto find = [&](OrbitApproach a, bool single, bool ortho) -> const RoundoffSeries& {
        for (const auto& s : e.series)
            if (s.approach == a && s.single_precision == single && s.orthonormalized == ortho)
                return s;
        ADD_FAILURE() << "no series";
        return e.series.front();
    };
    const auto& points = find(OrbitApproach::TransformPoints, true, false);
    const auto& matrix = find(OrbitApproach::UpdateMatrix, true, false);
    const auto& fixed = find(OrbitApproach::UpdateMatrix, true, true);
    const auto& rebuilt = find(OrbitApproach::RebuildFromAngle, true, false);
    ASSERT_EQ(points.samples.size(), 10u);
    EXPECT_EQ(points.samples.back().frame, 36000);
    EXPECT_EQ(points.label, "transform points, float");
    EXPECT_EQ(fixed.label, "update matrix, float, orthonormalised");
    // Transforming points in float breaks the moon's plane; updating the
    // matrix keeps it (a linear map preserves planarity) but the matrix
    // stops being orthonormal, which orthonormalising every frame prevents.
    EXPECT_GT(points.samples.back().coplanarity, 10 * matrix.samples.back().coplanarity);
    EXPECT_GT(matrix.samples.back().orthonormality, 10 * fixed.samples.back().orthonormality);
    EXPECT_EQ(points.samples.back().orthonormality, 0);
    // Double is far better than float for the accumulating approaches.
    EXPECT_GT(points.samples.back().drift,
              1e3 * find(OrbitApproach::TransformPoints, false, false).samples.back().drift);
    EXPECT_GT(rebuilt.samples.back().drift, 0);
}

TEST(Presets, TheMoonPresetIsHeldBesideTheKeys) {
    ViewerState state;
    const Scenario before = state.scenario();
    ASSERT_TRUE(state.open_preset(std::string(kRoundoffPresetName), kPresets));
    EXPECT_TRUE(state.roundoff_active());
    ASSERT_NE(state.roundoff_scenario(), nullptr);
    EXPECT_TRUE(state.roundoff_scenario()->roundoff);
    EXPECT_EQ(state.scenario(), before);  // keys, methods, observer untouched
    state.set_frame_size(800, 400);
    const Scenario exported = state.exported_scenario();
    EXPECT_TRUE(exported.roundoff);
    EXPECT_EQ(exported.image.width, 800);
    const auto parsed = parse_scenario(to_json(exported), "moon.json", "");
    ASSERT_TRUE(parsed) << parsed.error().message;
    EXPECT_EQ(*parsed, exported);
    const OrbitSetup setup = orbit_setup_for(*exported.roundoff);
    EXPECT_EQ(setup.frames, exported.roundoff->frames);
    EXPECT_EQ(setup.frames_per_orbit, exported.roundoff->frames_per_orbit);
    ASSERT_TRUE(state.open_preset("matrix-nonsense", kPresets));
    EXPECT_FALSE(state.roundoff_active());
    EXPECT_EQ(state.scenario().name, "matrix-nonsense");
}

}  // namespace
}  // namespace attitude::viewer
