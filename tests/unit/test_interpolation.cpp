// Each method's own rules: the ones SPEC section 4 and docs/conventions.md
// state, one test per rule.
#include "math/interpolate.hpp"
#include "math/orthonormalize.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;
using test::VecNear;

constexpr double kPi = std::numbers::pi;

TEST(Methods, IdsRoundTrip) {
    for (Method m : kAllMethods)
        EXPECT_EQ(parse_method(method_id(m)), m);
    EXPECT_FALSE(parse_method("lerp").has_value());
    EXPECT_EQ(method_id(kFiveMethods[3]), "slerp");
}

TEST(FixedLerp, InterpolatesTheAuthoredNumbersNotTheirPrincipalValues) {
    // 350 -> 10 degrees about z as authored goes the long way through 180.
    const Orientation k0(FixedAngles{AxisOrder::xyz(), Degrees(0), Degrees(0), Degrees(350)});
    const Orientation k1(FixedAngles{AxisOrder::xyz(), Degrees(0), Degrees(0), Degrees(10)});
    const Interpolated half = interpolate(Method::FixedLerp, k0, k1, 0.5);
    EXPECT_TRUE(MatNear(half.matrix, rotation_about(Axis::Z, Degrees(180)), 1e-15));
    // Slerp goes the short way through 0.
    EXPECT_TRUE(MatNear(interpolate(Method::Slerp, k0, k1, 0.5).matrix, Mat3::identity(), 1e-15));
}

TEST(FixedLerp, UsesTheRequestedOrderConvertingOtherKeys) {
    const Orientation k0(FixedAngles{AxisOrder::xyz(), Degrees(0), Degrees(0), Degrees(0)});
    const Orientation k1(AxisAngle{{0, 1, 0}, Degrees(60)});
    const AxisOrder zyx = *AxisOrder::parse("zyx");
    const Interpolated r = interpolate(Method::FixedLerp, k0, k1, 0.5, {zyx, QuatPath::Shortest});
    EXPECT_TRUE(MatNear(r.matrix, rotation_about(Axis::Y, Degrees(30)), 1e-15));
    // Euler zyx keys are fixed xyz keys with the same numbers (Eq 2.23).
    const Orientation e(EulerAngles{zyx, Degrees(370), Degrees(0), Degrees(0)});
    EXPECT_NEAR(Degrees(e.fixed(AxisOrder::xyz()).c).value, 370, 1e-12);
}

TEST(AxisAngleLerp, TurnsTheAxisAlongTheGreatCircleWhileTheAngleGoesLinearly) {
    const AxisAngle k0{{1, 0, 0}, Degrees(40)}, k1{{0, 1, 0}, Degrees(80)};
    const AxisAngle half = axis_angle_lerp(k0, k1, 0.5);
    EXPECT_TRUE(VecNear(half.axis, normalized(Vec3{1, 1, 0}), 1e-15));
    EXPECT_NEAR(Degrees(half.angle).value, 60, 1e-12);
    const AxisAngle quarter = axis_angle_lerp(k0, k1, 0.25);
    // A0 rotated about A0 x A1 = z by a quarter of 90 degrees.
    EXPECT_TRUE(
        VecNear(quarter.axis, rotation_about(Axis::Z, Degrees(22.5)) * Vec3{1, 0, 0}, 1e-15));
    EXPECT_NEAR(length(quarter.axis), 1.0, 1e-15);
}

TEST(AxisAngleLerp, ParallelAxesKeepA0) {
    const AxisAngle k0{{0, 0, 1}, Degrees(10)}, k1{{0, 0, 1}, Degrees(350)};
    const AxisAngle half = axis_angle_lerp(k0, k1, 0.5);
    EXPECT_EQ(half.axis, (Vec3{0, 0, 1}));
    EXPECT_NEAR(Degrees(half.angle).value, 180, 1e-12);
}

TEST(AxisAngleLerp, AntiparallelAxesTurnAboutA0WithTheSecondAngleNegated) {
    // (-z, 60) is (z, -60): the path stays about z, from 30 to -60.
    const AxisAngle k0{{0, 0, 1}, Degrees(30)}, k1{{0, 0, -1}, Degrees(60)};
    const AxisAngle r = axis_angle_lerp(k0, k1, 1.0 / 3.0);
    EXPECT_EQ(r.axis, (Vec3{0, 0, 1}));
    EXPECT_NEAR(Degrees(r.angle).value, 0, 1e-12);
    EXPECT_TRUE(MatNear(to_matrix(axis_angle_lerp(k0, k1, 1.0)), to_matrix(k1), 1e-15));
}

TEST(AxisAngleLerp, AZeroAngleBorrowsTheOtherAxis) {
    // From the identity, the path is a plain turn about K1's axis.
    const AxisAngle k0{{1, 0, 0}, Radians(0)}, k1{{0, 1, 0}, Degrees(90)};
    for (double t : {0.1, 0.5, 0.9}) {
        const AxisAngle r = axis_angle_lerp(k0, k1, t);
        EXPECT_EQ(r.axis, (Vec3{0, 1, 0}));
        EXPECT_NEAR(Degrees(r.angle).value, 90 * t, 1e-12);
    }
    const AxisAngle back = axis_angle_lerp(k1, k0, 0.5);
    EXPECT_EQ(back.axis, (Vec3{0, 1, 0}));
}

TEST(AxisAngleLerp, AuthoredFormIsUsedAsAuthored) {
    // 270 about x authored stays 270 (not canonical 90 about -x).
    const Orientation k0(AxisAngle{{1, 0, 0}, Degrees(0)});
    const Orientation k1(AxisAngle{{1, 0, 0}, Degrees(270)});
    const Interpolated third = interpolate(Method::AxisAngleLerp, k0, k1, 1.0 / 3.0);
    EXPECT_TRUE(MatNear(third.matrix, rotation_about(Axis::X, Degrees(90)), 1e-14));
}

TEST(Slerp, ShortestPathNegatesQ1WhenTheDotIsNegative) {
    const Quat q0 = Quat::identity();
    const Quat q1 = -to_quat(AxisAngle{{0, 0, 1}, Degrees(90)});  // same rotation, far sign
    const Quat half = slerp(q0, q1, 0.5);
    EXPECT_TRUE(SameRotation(half, to_quat(AxisAngle{{0, 0, 1}, Degrees(45)}), 1e-15));
    const Quat long_half = slerp_long_way(q0, q1, 0.5);
    // The long way from 0 to 90 about z passes through -135 about z.
    EXPECT_TRUE(SameRotation(long_half, to_quat(AxisAngle{{0, 0, 1}, Degrees(-135)}), 1e-15));
}

TEST(Slerp, NearlyEqualKeysAreStable) {
    const Quat q0 = normalized(Quat{0.3, -0.5, 0.2, 0.7});
    for (const double eps : {1e-6, 1e-9, 1e-12, 1e-15, 0.0}) {
        const Quat q1 = q0 * to_quat(AxisAngle{{0, 1, 0}, Radians(eps)});
        for (const double t : {0.0, 0.3, 1.0}) {
            const Quat q = slerp(q0, q1, t);
            ASSERT_TRUE(is_finite(q));
            ASSERT_NEAR(norm(q), 1.0, 1e-15);
            ASSERT_LE(rotation_angle_between(q, q0).value, eps * t + 1e-14);
        }
    }
}

TEST(Slerp, LongWayBetweenEqualRotationsIsAFullTurnAboutLocalX) {
    const Quat q0 = to_quat(AxisAngle{{0, 1, 0}, Degrees(30)});
    const Quat half = slerp_long_way(q0, q0, 0.5);
    ASSERT_TRUE(is_finite(half));
    // Halfway round a full turn is a half turn about the local x axis.
    EXPECT_TRUE(SameRotation(half, q0 * Quat{0, 1, 0, 0}, 1e-15));
    EXPECT_TRUE(SameRotation(slerp_long_way(q0, q0, 1.0), q0, 1e-15));
    EXPECT_TRUE(SameRotation(nlerp_long_way(q0, -q0, 0.5), q0 * Quat{0, 1, 0, 0}, 1e-15));
}

TEST(Slerp, AntipodalQuaternionKeysAreOneRotation) {
    // q and -q: the shortest way stays put; the long way goes a full turn.
    const Quat q = to_quat(AxisAngle{normalized(Vec3{1, 2, 3}), Degrees(75)});
    for (const double t : {0.25, 0.5, 0.75}) {
        EXPECT_TRUE(SameRotation(slerp(q, -q, t), q, 1e-15));
        EXPECT_NEAR(Degrees(rotation_angle_between(slerp_long_way(q, -q, t), q)).value,
                    t <= 0.5 ? 360 * t : 360 * (1 - t), 1e-9);
    }
}

TEST(ExpMapLerp, InterpolatesTheVectors) {
    const ExpMap k0{{kPi / 2, 0, 0}}, k1{{0, kPi / 2, 0}};
    EXPECT_TRUE(VecNear(expmap_lerp(k0, k1, 0.5).v, {kPi / 4, kPi / 4, 0}, 1e-16));
    // Authored keys beyond pi are reduced first: 3 pi/2 about z becomes -pi/2.
    const Orientation big(ExpMap{{0, 0, 1.5 * kPi}});
    EXPECT_TRUE(VecNear(big.exp_map().v, {0, 0, -0.5 * kPi}, 1e-15));
}

TEST(MatrixLerp, ReportsTheRawMatrixAndTheNearestRotation) {
    const Orientation k0(AxisAngle{{0, 0, 1}, Degrees(0)}), k1(AxisAngle{{0, 0, 1}, Degrees(120)});
    const Interpolated half = interpolate(Method::MatrixLerp, k0, k1, 0.5);
    // (I + Rz(120)) / 2: the xy block shrinks to cos 60 = 0.5 and turns 60.
    EXPECT_NEAR(half.matrix.determinant(), 0.25, 1e-15);
    EXPECT_TRUE(half.nearest_rotation_unique);
    EXPECT_TRUE(SameRotation(half.quat, to_quat(AxisAngle{{0, 0, 1}, Degrees(60)}), 1e-14));
}

TEST(MatrixLerpOrtho, UsesTheChapterCrossProductMethodAndFallsBackWhenSingular) {
    const Orientation k0(AxisAngle{{0, 1, 0}, Degrees(10)}), k1(AxisAngle{{0, 1, 0}, Degrees(70)});
    const Interpolated r = interpolate(Method::MatrixLerpOrtho, k0, k1, 0.5);
    EXPECT_TRUE(is_rotation(r.matrix, 1e-14));
    // Symmetric keys about y: the orthonormalised halfway is the true halfway.
    EXPECT_TRUE(MatNear(r.matrix, rotation_about(Axis::Y, Degrees(40)), 1e-14));
    // Figure 2.15's singular halfway has a zero first column: nearest rotation.
    const Orientation p(AxisAngle{{0, 1, 0}, Degrees(90)}), m(AxisAngle{{0, 1, 0}, Degrees(-90)});
    const Interpolated s = interpolate(Method::MatrixLerpOrtho, p, m, 0.5);
    EXPECT_TRUE(is_rotation(s.matrix, 1e-14));
    EXPECT_TRUE(MatNear(s.matrix, Mat3::identity(), 1e-12));
}

TEST(Nlerp, IsUnitAndOnTheSameArcAsSlerp) {
    const Quat q0 = Quat::identity(), q1 = to_quat(AxisAngle{{1, 0, 0}, Degrees(100)});
    const Quat n = nlerp(q0, q1, 0.3);
    EXPECT_NEAR(norm(n), 1.0, 1e-15);
    const AxisAngle aa = axis_angle_from_quat(n);
    EXPECT_TRUE(VecNear(aa.axis, {1, 0, 0}, 1e-15));
    // Not constant speed: at t = 0.3 nlerp is behind slerp's 30 degrees.
    EXPECT_LT(Degrees(aa.angle).value, 30.0);
    EXPECT_GT(Degrees(aa.angle).value, 25.0);
}

}  // namespace
}  // namespace attitude
