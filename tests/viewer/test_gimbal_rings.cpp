// The fixed-angle method's gimbal.
#include <gtest/gtest.h>

#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

FixedAngles fixed(const char* order, double a, double b, double c) {
    return {*AxisOrder::parse(order), Degrees(a), Degrees(b), Degrees(c)};
}

TEST(GimbalRings, AtZeroNinetyZeroXyzTheOuterAndInnerAxesAreParallel) {
    const GimbalRings g = gimbal_rings(fixed("xyz", 0, 90, 0));
    EXPECT_NEAR(std::fabs(dot(g.rings[0].axis, g.rings[2].axis)), 1, 1e-12);
    EXPECT_NEAR(g.lock_alignment, 1, 1e-12);
    EXPECT_TRUE(g.near_lock);
    // The outer ring turns with c about world z; the inner with a, now on z too.
    EXPECT_EQ(g.rings[0].angle_name, 'c');
    EXPECT_EQ(g.rings[0].local_axis, Axis::Z);
    EXPECT_EQ(g.rings[2].angle_name, 'a');
    EXPECT_EQ(g.rings[2].local_axis, Axis::X);
    EXPECT_NEAR(std::fabs(g.rings[2].axis.z), 1, 1e-12);
}

TEST(GimbalRings, AwayFromLockNoTwoAxesAreParallel) {
    const GimbalRings g = gimbal_rings(fixed("xyz", 10, 20, 30));
    EXPECT_FALSE(g.near_lock);
    EXPECT_NEAR(g.lock_alignment, std::sin(to_radians(20)), 1e-12);  // |z . Rz Ry x| = sin b
    // The middle ring's axis is always perpendicular to both others.
    EXPECT_NEAR(dot(g.rings[1].axis, g.rings[0].axis), 0, 1e-12);
    EXPECT_NEAR(dot(g.rings[1].axis, g.rings[2].axis), 0, 1e-12);
}

TEST(GimbalRings, EachRingLiesAcrossItsAxisAndTheInnerCarriesTheAircraft) {
    const FixedAngles f = fixed("zxy", -40, 25, 70);
    const GimbalRings g = gimbal_rings(f, 2.0, 32);
    for (const GimbalRing& ring : g.rings) {
        ASSERT_EQ(ring.points.size(), 33u);
        EXPECT_EQ(ring.points.front(), ring.points.back());
        for (const Vec3& p : ring.points) {
            EXPECT_NEAR(dot(p, ring.axis), 0, 1e-12);
            EXPECT_NEAR(length(p), ring.radius, 1e-12);
        }
    }
    EXPECT_EQ(g.rings[0].radius, 2.0);
    EXPECT_GT(g.rings[0].radius, g.rings[1].radius);
    EXPECT_GT(g.rings[1].radius, g.rings[2].radius);
    // The inner ring's axis is the aircraft's own axes[0] after the rotation.
    EXPECT_NEAR(length(g.rings[2].axis - to_matrix(f) * Vec3{0, 0, 1}), 0,
                1e-12);  // zxy: axes[0] = z
}

TEST(GimbalRings, ProperEulerOrdersLockAtZero) {
    EXPECT_TRUE(gimbal_rings(fixed("xyx", 30, 0, 40)).near_lock);
    EXPECT_FALSE(gimbal_rings(fixed("xyx", 30, 90, 40)).near_lock);
}

TEST(GimbalRings, TheStateShowsTheFixedMethodsAnglesAtT) {
    ViewerState state;  // the bundled comparison: fixed xyz (0, 90, 0) to (90, 45, 90)
    state.playback().set_t(0.5);
    // Fixed-angle lerp at t = 0.5: (45, 67.5, 45); the middle angle sets how
    // near the outer and inner rings are to one plane.
    const GimbalRings g = state.current_gimbal_rings();
    EXPECT_NEAR(g.lock_alignment, std::sin(to_radians(67.5)), 1e-12);
}

}  // namespace
}  // namespace attitude::viewer
