// The chapter's worked examples, each recomputed by the library from its
// inputs rather than typed in from the book. Where the printed value is wrong,
// the test asserts the mathematics and says so.
#include <cmath>

#include "core/orientation_spec.hpp"
#include "math/interpolate.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;
using test::VecNear;

// Section 2.1.5: the aircraft at (20, -10, 35) with its nose toward (23, -14, 40).
struct AircraftPlacement : ::testing::Test {
    const Vec3 centre{20, -10, 35};
    const Vec3 target{23, -14, 40};
    const Vec3 d = target - centre;  // the desired orientation vector
};

TEST_F(AircraftPlacement, OrientationVectorIsThreeMinusFourFive) {
    EXPECT_EQ(d, (Vec3{3, -4, 5}));
    EXPECT_DOUBLE_EQ(dot(d, d), 50.0);
}

TEST_F(AircraftPlacement, PitchAndYawMatricesOfEqs2_16And2_17) {
    // Pitch: rotate (0, 0, |d|) about x until its y is -4: sin psi = 4/|d|.
    // Yaw: the projection (3, 0, 5) on the xz plane: sin phi = 3/sqrt(34).
    const double psi = std::atan2(-d.y, std::hypot(d.x, d.z));
    const double phi = std::atan2(d.x, d.z);
    const Mat3 rx = rotation_about(Axis::X, Radians(psi));
    const Mat3 ry = rotation_about(Axis::Y, Radians(phi));
    const double s17 = std::sqrt(17.0), s2 = std::sqrt(2.0), s34 = std::sqrt(34.0);
    EXPECT_TRUE(
        MatNear(rx, Mat3::from_rows({1, 0, 0}, {0, s17 / 5, -2 * s2 / 5}, {0, 2 * s2 / 5, s17 / 5}),
                1e-15));
    EXPECT_TRUE(MatNear(
        ry, Mat3::from_rows({5 / s34, 0, 3 / s34}, {0, 1, 0}, {-3 / s34, 0, 5 / s34}), 1e-15));
    // Eq 2.16 also writes the entries as sqrt(34)/sqrt(50) and 4/sqrt(50).
    EXPECT_NEAR(rx(1, 1), std::sqrt(34.0) / std::sqrt(50.0), 1e-15);
    EXPECT_NEAR(rx(2, 1), 4 / std::sqrt(50.0), 1e-15);
    // P' = Ry Rx P takes the nose (+z) onto the orientation vector.
    EXPECT_TRUE(VecNear(ry * rx * Vec3{0, 0, std::sqrt(50.0)}, d, 1e-14));
}

TEST_F(AircraftPlacement, DirectionCosinesOfEq2_20EqualRyRx) {
    // u = y x w and v = w x u before normalising (section 2.1.5).
    const Vec3 u = cross(Vec3{0, 1, 0}, d);
    const Vec3 v = cross(d, u);
    EXPECT_EQ(u, (Vec3{5, 0, -3}));
    EXPECT_EQ(v, (Vec3{12, 34, 20}));

    const auto m = look_rotation(d);
    ASSERT_TRUE(m.has_value());
    EXPECT_TRUE(
        MatNear(*m, Mat3::from_columns(normalized(u), normalized(v), normalized(d)), 1e-15));
    // The printed entries of Eq 2.20.
    const double s2 = std::sqrt(2.0), s17 = std::sqrt(17.0), s34 = std::sqrt(34.0);
    EXPECT_TRUE(MatNear(*m,
                        Mat3::from_rows({5 / s34, 6 / (5 * s17), 3 / (5 * s2)},
                                        {0, s17 / 5, -2 * s2 / 5}, {-3 / s34, 2 / s17, 1 / s2}),
                        1e-15));

    const double psi = std::atan2(-d.y, std::hypot(d.x, d.z));
    const double phi = std::atan2(d.x, d.z);
    const Mat3 ry_rx =
        rotation_about(Axis::Y, Radians(phi)) * rotation_about(Axis::X, Radians(psi));
    EXPECT_TRUE(MatNear(*m, ry_rx, 1e-15));
    // Rx Ry (the other order) is a different orientation: the order matters.
    const Mat3 rx_ry =
        rotation_about(Axis::X, Radians(psi)) * rotation_about(Axis::Y, Radians(phi));
    EXPECT_GT(max_abs_difference(*m, rx_ry), 0.1);
}

TEST_F(AircraftPlacement, LookSpecGivesTheSameMatrixAndAFixedAngleReading) {
    const auto key = parse_orientation_spec("look:3,-4,5");
    ASSERT_TRUE(key.ok()) << key.error().message;
    EXPECT_TRUE(MatNear(key->matrix(), *look_rotation(d), 1e-15));
    // Ry(phi) Rx(psi) is fixed xyz (psi, phi, 0): no roll, as the chapter says.
    const FixedAngles f = fixed_from_matrix(key->matrix(), AxisOrder::xyz());
    EXPECT_NEAR(f.a.value, std::asin(4 / std::sqrt(50.0)), 1e-14);
    EXPECT_NEAR(f.b.value, std::asin(3 / std::sqrt(34.0)), 1e-14);
    EXPECT_NEAR(f.c.value, 0.0, 1e-14);

    // The full placement: translate the rotated aircraft to its centre.
    const Mat4 placement = Mat4::affine(key->matrix(), centre);
    EXPECT_TRUE(VecNear(placement.transform_point(Vec3{0, 0, std::sqrt(50.0)}), target, 1e-13));
}

// Figure 2.15: halfway between +90 and -90 degrees about y is not a rotation.
TEST(MatrixNonsense, HalfwayBetweenPlusAndMinus90AboutYCollapses) {
    const Mat3 plus = rotation_about(Axis::Y, Degrees(90));
    const Mat3 minus = rotation_about(Axis::Y, Degrees(-90));
    EXPECT_TRUE(MatNear(plus, Mat3::from_rows({0, 0, 1}, {0, 1, 0}, {-1, 0, 0}), 1e-16));
    EXPECT_TRUE(MatNear(minus, Mat3::from_rows({0, 0, -1}, {0, 1, 0}, {1, 0, 0}), 1e-16));
    const Mat3 half = matrix_lerp(plus, minus, 0.5);
    EXPECT_TRUE(MatNear(half, Mat3::from_rows({0, 0, 0}, {0, 1, 0}, {0, 0, 0}), 1e-16));
    EXPECT_NEAR(half.determinant(), 0.0, 1e-16);
    // ‖MᵀM − I‖_F = sqrt(1 + 1) for diag(0, 1, 0).
    EXPECT_NEAR(orthonormality_error(half), std::sqrt(2.0), 1e-15);
    // Every rotation about y is equally near; the stated choice is the identity.
    const NearestRotation nearest = nearest_rotation(half);
    EXPECT_FALSE(nearest.unique);
    EXPECT_TRUE(SameRotation(nearest.quat, Quat::identity(), 1e-12));
}

// Figures 2.17 to 2.19: fixed xyz (0, 90, 0) -> (90, 45, 90).
struct GimbalExample : ::testing::Test {
    const FixedAngles k0{AxisOrder::xyz(), Degrees(0), Degrees(90), Degrees(0)};
    const FixedAngles k1{AxisOrder::xyz(), Degrees(90), Degrees(45), Degrees(90)};
};

TEST_F(GimbalExample, SecondKeyIsA45DegreeXRotationOfTheFirst) {
    // K1 = Rx(45) K0: the chapter's "45-degree x-axis rotation from the first".
    const Mat3 delta = to_matrix(k1) * to_matrix(k0).transposed();
    EXPECT_TRUE(MatNear(delta, rotation_about(Axis::X, Degrees(45)), 1e-15));
}

TEST_F(GimbalExample, FirstKeyIsInGimbalLock) {
    // At b = 90 the first and last axes coincide: (0, 90, 0) and (90, 90, 90)
    // are the same orientation, and a small change of a is one of c.
    const FixedAngles same{AxisOrder::xyz(), Degrees(90), Degrees(90), Degrees(90)};
    EXPECT_TRUE(MatNear(to_matrix(k0), to_matrix(same), 1e-15));
    const FixedAngles da{AxisOrder::xyz(), Degrees(1), Degrees(90), Degrees(0)};
    const FixedAngles dc{AxisOrder::xyz(), Degrees(0), Degrees(90), Degrees(-1)};
    EXPECT_TRUE(MatNear(to_matrix(da), to_matrix(dc), 1e-15));
    // The stated extraction at gimbal lock puts it all in a, with c = 0.
    const FixedAngles back = fixed_from_matrix(to_matrix(da), AxisOrder::xyz());
    EXPECT_NEAR(Degrees(back.a).value, 1.0, 1e-9);
    EXPECT_NEAR(Degrees(back.b).value, 90.0, 1e-6);
    EXPECT_EQ(back.c.value, 0.0);
}

TEST_F(GimbalExample, DirectHalfwayAnglesAreTheAverages) {
    const FixedAngles half = fixed_lerp(k0, k1, 0.5);
    EXPECT_NEAR(Degrees(half.a).value, 45.0, 1e-12);
    EXPECT_NEAR(Degrees(half.b).value, 67.5, 1e-12);
    EXPECT_NEAR(Degrees(half.c).value, 45.0, 1e-12);
}

TEST_F(GimbalExample, TrueHalfwayIs90_67_5_90NotThePrinted90_22_5_90) {
    // The true halfway orientation is 22.5 degrees about x from each key:
    // Rx(22.5) K0. Slerp finds it. Its fixed xyz angles are (90, 67.5, 90);
    // the chapter prints (90, 22.5, 90), which is 45 degrees away from it
    // (it is the orientation past K1, not between the keys).
    const Orientation o0(k0), o1(k1);
    const Interpolated half = interpolate(Method::Slerp, o0, o1, 0.5);
    const Mat3 expected = rotation_about(Axis::X, Degrees(22.5)) * to_matrix(k0);
    EXPECT_TRUE(MatNear(half.matrix, expected, 1e-15));
    EXPECT_NEAR(Degrees(rotation_angle_between(half.quat, o0.quat())).value, 22.5, 1e-12);
    EXPECT_NEAR(Degrees(rotation_angle_between(half.quat, o1.quat())).value, 22.5, 1e-12);

    const FixedAngles angles = fixed_from_matrix(half.matrix, AxisOrder::xyz());
    EXPECT_NEAR(Degrees(angles.a).value, 90.0, 1e-12);
    EXPECT_NEAR(Degrees(angles.b).value, 67.5, 1e-12);
    EXPECT_NEAR(Degrees(angles.c).value, 90.0, 1e-12);

    const FixedAngles printed{AxisOrder::xyz(), Degrees(90), Degrees(22.5), Degrees(90)};
    EXPECT_NEAR(Degrees(rotation_angle_between(to_quat(printed), half.quat)).value, 45.0, 1e-12);

    // And the direct lerp of the angles swings out of the path: 17.1 degrees
    // from the true halfway orientation.
    const Interpolated direct = interpolate(Method::FixedLerp, o0, o1, 0.5);
    EXPECT_GT(Degrees(rotation_angle_between(direct.quat, half.quat)).value, 17.0);
}

// Eq 2.23: Euler xyz (a, b, c) is fixed zyx (c, b, a), for every order.
TEST(EulerEqualsFixedReversed, ForEveryOrder) {
    test::Random rnd(2023);
    for (const AxisOrder order : AxisOrder::all()) {
        for (int k = 0; k < 50; ++k) {
            const Radians a(rnd.uniform(-3, 3)), b(rnd.uniform(-3, 3)), c(rnd.uniform(-3, 3));
            const Mat3 euler = to_matrix(EulerAngles{order, a, b, c});
            const Mat3 fixed = to_matrix(FixedAngles{order.reversed(), c, b, a});
            ASSERT_TRUE(MatNear(euler, fixed, 1e-15)) << order.name();
            // Eq 2.22's construction: the local y rotation is Rx(a) Ry(b) Rx(-a)
            // applied after Rx(a).
        }
    }
    const Radians a(0.3), b(-0.7);
    const Mat3 local_y =
        rotation_about(Axis::X, a) * rotation_about(Axis::Y, b) * rotation_about(Axis::X, -a);
    EXPECT_TRUE(MatNear(local_y * rotation_about(Axis::X, a),
                        rotation_about(Axis::X, a) * rotation_about(Axis::Y, b), 1e-15));
}

}  // namespace
}  // namespace attitude
