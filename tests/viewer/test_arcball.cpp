// Shoemake's arcball as pure math (src/math/arcball.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "math/arcball.hpp"
#include "math/rotation.hpp"
#include "unit/test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;

const ArcballCircle kBall{100, 100, 50};

TEST(Arcball, CentreOfTheBallIsTheFrontPole) {
    const Vec3 p = arcball_point(kBall, 100, 100);
    EXPECT_DOUBLE_EQ(p.x, 0);
    EXPECT_DOUBLE_EQ(p.y, 0);
    EXPECT_DOUBLE_EQ(p.z, 1);
}

TEST(Arcball, ScreenYDownIsBallYUp) {
    const Vec3 p = arcball_point(kBall, 100, 75);  // half the radius above the centre
    EXPECT_DOUBLE_EQ(p.x, 0);
    EXPECT_DOUBLE_EQ(p.y, 0.5);
    EXPECT_NEAR(p.z, std::sqrt(0.75), 1e-15);
}

TEST(Arcball, PointsOutsideTheCircleGoToTheRim) {
    const Vec3 p = arcball_point(kBall, 100 + 300, 100 - 400);
    EXPECT_NEAR(p.x, 0.6, 1e-15);
    EXPECT_NEAR(p.y, 0.8, 1e-15);
    EXPECT_EQ(p.z, 0);
}

TEST(Arcball, DragTurnsByTwiceTheArcAboutTheirCrossProduct) {
    for (double arc_deg : {1.0, 10.0, 30.0, 60.0, 89.0}) {
        const double a = to_radians(arc_deg);
        const Vec3 p0{0, 0, 1}, p1{std::sin(a), 0, std::cos(a)};  // z toward x: about +y
        const Quat q = arcball_rotation(p0, p1);
        EXPECT_NEAR(norm(q), 1, 1e-15);
        const AxisAngle aa = axis_angle_from_quat(q);
        EXPECT_NEAR(Degrees(aa.angle).value, 2 * arc_deg, 1e-9) << arc_deg;
        EXPECT_NEAR(aa.axis.y, 1, 1e-12);
    }
}

TEST(Arcball, DraggingBackUndoesTheDrag) {
    const Vec3 p0 = arcball_point(kBall, 90, 120), p1 = arcball_point(kBall, 130, 80);
    const Quat there = arcball_rotation(p0, p1), back = arcball_rotation(p1, p0);
    EXPECT_NEAR(Degrees(rotation_angle_between(then(there, back), Quat::identity())).value, 0,
                1e-9);
}

TEST(Arcball, BallFrameIsAProperRotationOfTheObserversBasis) {
    const auto basis = view_basis({{3, 2, 5}, {0, 0, 0}});
    ASSERT_TRUE(basis);
    const Mat3 b = ball_to_world(*basis);
    EXPECT_NEAR(b.determinant(), 1, 1e-12);
    EXPECT_TRUE(is_rotation(b, 1e-12));
    // Out of the screen is toward the observer.
    const Vec3 out = b * Vec3{0, 0, 1};
    EXPECT_GT(dot(out, Vec3{3, 2, 5}), 0);
}

TEST(Arcball, WorldRotationFollowsTheView) {
    // Looking down -x from +x: screen right is world -z, up is +y. A
    // horizontal drag turns about the world's up; a vertical one about the
    // screen's right axis, world -z.
    const auto basis = view_basis({{5, 0, 0}, {0, 0, 0}});
    ASSERT_TRUE(basis);
    const Vec3 p0{0, 0, 1};
    const double a = to_radians(20);
    const Quat horizontal = arcball_world_rotation(*basis, p0, {std::sin(a), 0, std::cos(a)});
    const AxisAngle h = axis_angle_from_quat(horizontal);
    EXPECT_NEAR(h.axis.y, 1, 1e-12);
    EXPECT_NEAR(Degrees(h.angle).value, 40, 1e-9);
    const Quat vertical = arcball_world_rotation(*basis, p0, {0, std::sin(a), std::cos(a)});
    const AxisAngle v = axis_angle_from_quat(vertical);
    // z toward y in the ball is about the ball's -x, which is world +z.
    EXPECT_NEAR(v.axis.z, 1, 1e-12) << test::str(v.axis);
}

TEST(Arcball, SnapRoundsTheAngleAboutItsAxis) {
    const Vec3 axis = normalized(Vec3{1, 2, 3});
    const auto snap = [&](double deg) {
        return axis_angle_from_quat(
            snapped_to_step(to_quat(AxisAngle{axis, Degrees(deg)}), Degrees(15)));
    };
    EXPECT_NEAR(Degrees(snap(37).angle).value, 30, 1e-9);
    EXPECT_NEAR(Degrees(snap(38).angle).value, 45, 1e-9);
    EXPECT_NEAR(Degrees(snap(179).angle).value, 180, 1e-9);
    EXPECT_NEAR(length(snap(37).axis - axis), 0, 1e-12);
    EXPECT_EQ(snapped_to_step(to_quat(AxisAngle{axis, Degrees(7)}), Degrees(15)), Quat::identity());
}

}  // namespace
}  // namespace attitude
