// Orbit, pan, zoom and typed-in observers.
#include <gtest/gtest.h>

#include "scene/shot.hpp"
#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

Scenario::ObserverSettings observer_at(Vec3 eye, Vec3 coi = {0, 0, 0}) {
    Scenario::ObserverSettings o;
    o.eye = eye;
    o.coi = coi;
    return o;
}

double elevation_deg(const Scenario::ObserverSettings& o) {
    const Vec3 d = o.eye - o.coi;
    return to_degrees(std::asin(d.y / length(d)));
}

TEST(Orbit, KeepsTheCoiAndTheDistance) {
    const auto o = observer_at({3, 2, 5}, {0.5, -0.25, 1});
    const auto r = orbited(o, 37, -12, 640, 480);
    EXPECT_EQ(r.coi, o.coi);
    EXPECT_NEAR(length(r.eye - r.coi), length(o.eye - o.coi), 1e-12);
    EXPECT_EQ(r.fov_deg, o.fov_deg);
}

TEST(Orbit, AFullWidthDragIsHalfATurnAboutWorldUp) {
    const auto r = orbited(observer_at({0, 0, 5}), 640, 0, 640, 480);
    EXPECT_NEAR(r.eye.x, 0, 1e-12);
    EXPECT_NEAR(r.eye.z, -5, 1e-12);
    // Dragging right moves the eye to its left (-x seen from +z).
    const auto small = orbited(observer_at({0, 0, 5}), 10, 0, 640, 480);
    EXPECT_LT(small.eye.x, 0);
}

TEST(Orbit, ElevationStopsShortOfThePoles) {
    const auto up = orbited(observer_at({0, 0, 5}), 0, 1e6, 640, 480);
    EXPECT_NEAR(elevation_deg(up), kMaxOrbitElevationDeg, 1e-9);
    const auto down = orbited(observer_at({0, 0, 5}), 0, -1e6, 640, 480);
    EXPECT_NEAR(elevation_deg(down), -kMaxOrbitElevationDeg, 1e-9);
    const auto half =
        orbited(observer_at({0, 0, 5}), 0, 240, 640, 480);  // half the height: 45 degrees
    EXPECT_NEAR(elevation_deg(half), 45, 1e-9);
    EXPECT_TRUE(view_basis({up.eye, up.coi}));
    EXPECT_FALSE(view_basis({up.eye, up.coi})->degenerate_up);
}

TEST(Pan, TheCoiFollowsTheMouse) {
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    s.observer = observer_at({3, 2, 5});
    s.observer.fov_axis = FovAxis::Horizontal;
    const Rect viewport{0, 0, 640, 480};
    const Vec3 old_coi = s.observer.coi;
    const auto screen_of = [&](const Scenario& sc, Vec3 p) {
        return *run_pipeline(
                    scene::stage_matrices(scene::frame_spec(sc, 0), viewport, Mat3::identity()),
                    {640, 480}, p)
                    .screen;
    };
    const Vec3 before = screen_of(s, old_coi);
    Scenario moved = s;
    moved.observer = panned(s.observer, 40, -25, 640, 480);
    EXPECT_NEAR(
        length((moved.observer.eye - moved.observer.coi) - (s.observer.eye - s.observer.coi)), 0,
        1e-12);
    const Vec3 after = screen_of(moved, old_coi);
    EXPECT_NEAR(after.x - before.x, 40, 1e-9);
    EXPECT_NEAR(after.y - before.y, -25, 1e-9);
}

TEST(Zoom, ScalesTheDistanceAlongTheViewAndStaysPositive) {
    const auto o = observer_at({3, 2, 5}, {1, 1, 1});
    const auto closer = zoomed(o, 2);
    EXPECT_NEAR(length(closer.eye - closer.coi), 0.81 * length(o.eye - o.coi), 1e-12);
    EXPECT_NEAR(length(cross(closer.eye - closer.coi, o.eye - o.coi)), 0, 1e-12);
    const auto far_in = zoomed(o, 1e6);
    EXPECT_NEAR(length(far_in.eye - far_in.coi), kMinZoomDistance, 1e-12);
    const auto far_out = zoomed(o, -1e6);
    EXPECT_NEAR(length(far_out.eye - far_out.coi), 0.9 * o.far, 1e-9);
    EXPECT_EQ(zoomed(o, std::nan("")).eye, o.eye);
}

TEST(ObserverEdit, RefusesBadValuesAndKeepsTheObserver) {
    ViewerState state;
    const auto before = state.scenario().observer;
    EXPECT_FALSE(state.set_observer({1, 1, 1}, {1, 1, 1}, {0, 1, 0}));
    EXPECT_FALSE(state.set_observer({1, 1, 1}, {0, 0, 0}, {0, 0, 0}));
    EXPECT_FALSE(state.set_observer({std::nan(""), 1, 1}, {0, 0, 0}, {0, 1, 0}));
    EXPECT_EQ(state.scenario().observer, before);
    EXPECT_EQ(state.message().level, Message::Level::Error);
}

TEST(ObserverEdit, UpParallelToTheViewUsesTheFallbackAndSaysSo) {
    ViewerState state;
    ASSERT_TRUE(state.set_observer({0, 5, 0}, {0, 0, 0}, {0, 1, 0}));
    EXPECT_EQ(state.scenario().observer.eye, (Vec3{0, 5, 0}));
    EXPECT_EQ(state.message().level, Message::Level::Info);
    EXPECT_NE(state.message().text.find("fallback"), std::string::npos);
    const auto basis = state.view_basis_now();
    ASSERT_TRUE(basis);
    EXPECT_TRUE(basis->degenerate_up);
    state.reset_view();
    EXPECT_EQ(state.scenario().observer, Scenario{}.observer);
}

}  // namespace
}  // namespace attitude::viewer
