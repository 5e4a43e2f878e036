// Conversions between every pair of representations, round trips, and the
// singular places: gimbal lock, angles near 0 and 180 degrees, q versus -q,
// matrices slightly off orthonormal.
#include "math/orientation.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;
using test::VecNear;

constexpr double kPi = std::numbers::pi;

TEST(AxisOrder, ParsesTheTwelveAndRejectsTheRest) {
    EXPECT_EQ(AxisOrder::all().size(), 12u);
    for (const AxisOrder o : AxisOrder::all()) {
        const auto back = AxisOrder::parse(o.name());
        ASSERT_TRUE(back.has_value());
        EXPECT_EQ(*back, o);
    }
    for (const char* bad : {"", "x", "xy", "xxy", "xyy", "xyzx", "abc", "xy z"})
        EXPECT_FALSE(AxisOrder::parse(bad).has_value()) << bad;
    EXPECT_TRUE(AxisOrder::parse("xyx")->repeats_first_axis());
    EXPECT_EQ(AxisOrder::parse("xzy")->reversed().name(), "yzx");
}

TEST(FixedAngles, XyzIsRzRyRx) {
    const FixedAngles f{AxisOrder::xyz(), Degrees(10), Degrees(45), Degrees(90)};
    EXPECT_TRUE(
        MatNear(to_matrix(f),
                rotation_about(Axis::Z, Degrees(90)) * rotation_about(Axis::Y, Degrees(45)) *
                    rotation_about(Axis::X, Degrees(10)),
                0.0));
    EXPECT_TRUE(SameRotation(to_quat(f), quat_from_matrix(to_matrix(f)), 1e-15));
}

TEST(FixedAngles, ExtractionRoundTripsInThePrincipalRangeForEveryOrder) {
    test::Random rnd(101);
    for (const AxisOrder order : AxisOrder::all()) {
        const bool proper = order.repeats_first_axis();
        for (int k = 0; k < 300; ++k) {
            const Radians a(rnd.uniform(-kPi, kPi)), c(rnd.uniform(-kPi, kPi));
            const Radians b(proper ? rnd.uniform(0.01, kPi - 0.01)
                                   : rnd.uniform(-kPi / 2 + 0.01, kPi / 2 - 0.01));
            const FixedAngles f{order, a, b, c};
            const FixedAngles back = fixed_from_matrix(to_matrix(f), order);
            ASSERT_NEAR(back.a.value, a.value, 1e-12) << order.name();
            ASSERT_NEAR(back.b.value, b.value, 1e-12) << order.name();
            ASSERT_NEAR(back.c.value, c.value, 1e-12) << order.name();
        }
    }
}

TEST(FixedAngles, ExtractionReproducesAnyRotationForEveryOrder) {
    test::Random rnd(102);
    for (const AxisOrder order : AxisOrder::all()) {
        for (int k = 0; k < 300; ++k) {
            const Mat3 m = to_matrix(rnd.rotation());
            const FixedAngles f = fixed_from_matrix(m, order);
            ASSERT_TRUE(MatNear(to_matrix(f), m, 1e-14)) << order.name();
            const double b = f.b.value;
            if (order.repeats_first_axis()) {
                ASSERT_GE(b, 0.0);
                ASSERT_LE(b, kPi);
            } else {
                ASSERT_GE(b, -kPi / 2);
                ASSERT_LE(b, kPi / 2);
            }
            ASSERT_GT(f.a.value, -kPi - 1e-15);
            ASSERT_LE(f.a.value, kPi);
            const EulerAngles e = euler_from_matrix(m, order);
            ASSERT_TRUE(MatNear(to_matrix(e), m, 1e-14)) << order.name();
        }
    }
}

TEST(FixedAngles, MinusZeroEntriesStillGivePlus180) {
    // A half turn about y has exact zeros, some of them -0.0 after the sign
    // flips of the extraction; atan2(-0.0, -1) is -180, outside (-180, 180].
    const Mat3 m = to_matrix(Quat{0, 0, 1, 0});
    for (const AxisOrder order : AxisOrder::all()) {
        const FixedAngles f = fixed_from_matrix(m, order);
        ASSERT_GT(f.a.value, -kPi) << order.name();
        ASSERT_GT(f.c.value, -kPi) << order.name();
        ASSERT_TRUE(MatNear(to_matrix(f), m, 1e-15)) << order.name();
    }
    const FixedAngles zyx = fixed_from_matrix(m, *AxisOrder::parse("zyx"));
    EXPECT_EQ(Degrees(zyx.a).value, 180.0);
    EXPECT_EQ(Degrees(zyx.c).value, 180.0);
}

TEST(FixedAngles, GimbalLockGivesTheStatedChoiceForEveryOrder) {
    test::Random rnd(103);
    for (const AxisOrder order : AxisOrder::all()) {
        const bool proper = order.repeats_first_axis();
        for (const double b :
             proper ? std::vector<double>{0.0, kPi} : std::vector<double>{kPi / 2, -kPi / 2}) {
            for (int k = 0; k < 50; ++k) {
                const FixedAngles f{order, Radians(rnd.uniform(-3, 3)), Radians(b),
                                    Radians(rnd.uniform(-3, 3))};
                const Mat3 m = to_matrix(f);
                const FixedAngles back = fixed_from_matrix(m, order);
                ASSERT_EQ(back.c.value, 0.0) << order.name();
                ASSERT_TRUE(MatNear(to_matrix(back), m, 1e-12)) << order.name() << " b=" << b;
            }
        }
    }
}

TEST(FixedAngles, NearGimbalLockStillReproducesTheMatrix) {
    for (const AxisOrder order : AxisOrder::all()) {
        const double edge = order.repeats_first_axis() ? 0.0 : kPi / 2;
        for (const double eps : {1e-4, 1e-7, 1e-9, 1e-11, 1e-13}) {
            const FixedAngles f{order, Radians(0.4), Radians(edge - eps), Radians(-1.1)};
            const Mat3 m = to_matrix(f);
            const FixedAngles back = fixed_from_matrix(m, order);
            ASSERT_TRUE(MatNear(to_matrix(back), m, 1e-9)) << order.name() << " eps=" << eps;
        }
    }
}

TEST(QuatFromMatrix, RoundTripsAndIsCanonical) {
    test::Random rnd(104);
    for (int k = 0; k < 2000; ++k) {
        const Quat q = rnd.rotation();
        const Quat back = quat_from_matrix(to_matrix(q));
        ASSERT_TRUE(SameRotation(back, q, 2e-15)) << k;
        ASSERT_GE(back.w, 0.0);
        ASSERT_NEAR(norm(back), 1.0, 1e-15);
    }
}

TEST(QuatFromMatrix, EveryShepperdBranchNearHalfTurns) {
    // 180 degrees about each axis and near it: w is (nearly) 0, so the trace
    // branch would divide by almost nothing; the largest diagonal wins.
    for (const Vec3 axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, normalized(Vec3{1, 1, 1}),
                            normalized(Vec3{-1, 2, 0.5})}) {
        for (const double angle : {kPi, kPi - 1e-9, kPi - 1e-5, kPi + 1e-7}) {
            const Quat q = to_quat(AxisAngle{axis, Radians(angle)});
            const Quat back = quat_from_matrix(to_matrix(q));
            ASSERT_TRUE(SameRotation(back, q, 1e-15)) << test::str(axis) << " " << angle;
        }
    }
    // Exactly 180 degrees: w == 0 and the first non-zero component is positive.
    const Quat half_turn = quat_from_matrix(rotation_about(Axis::Y, Radians(kPi)));
    EXPECT_NEAR(half_turn.w, 0.0, 1e-16);
    EXPECT_GT(half_turn.y, 0.0);
    EXPECT_EQ(canonical(Quat{0, 0, -1, 0}), (Quat{0, 0, 1, 0}));
    EXPECT_EQ(canonical(Quat{0, -0.0, 0, -1}), (Quat{0, 0.0, 0, 1}));
}

TEST(QuatFromMatrix, SlightlyOffOrthonormalMatricesGiveTheNearbyRotation) {
    test::Random rnd(105);
    for (int k = 0; k < 500; ++k) {
        const Quat q = rnd.rotation();
        Mat3 m = to_matrix(q);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                m(i, j) += rnd.uniform(-1e-7, 1e-7);
        const Quat back = quat_from_matrix(m);
        ASSERT_NEAR(norm(back), 1.0, 1e-15);
        ASSERT_LT(rotation_angle_between(back, q).value, 1e-6);
        ASSERT_LT(rotation_angle_between(nearest_rotation(m).quat, q).value, 1e-6);
    }
}

TEST(NearestRotation, IsTheRotationForARotationAndBeatsOthersOtherwise) {
    test::Random rnd(106);
    for (int k = 0; k < 300; ++k) {
        const Quat q = rnd.rotation();
        const NearestRotation n = nearest_rotation(to_matrix(q));
        ASSERT_TRUE(n.unique);
        ASSERT_TRUE(SameRotation(n.quat, q, 1e-13));

        // For an arbitrary matrix, no random rotation is nearer in Frobenius norm.
        Mat3 m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                m(i, j) = rnd.uniform(-1, 1);
        const double best = frobenius_norm(to_matrix(nearest_rotation(m).quat) - m);
        for (int trial = 0; trial < 50; ++trial) {
            const Quat r = nearest_rotation(m).quat *
                           to_quat(AxisAngle{rnd.unit_vector(), Radians(rnd.uniform(1e-3, 0.3))});
            ASSERT_LE(best, frobenius_norm(to_matrix(r) - m) + 1e-12);
        }
    }
}

TEST(AxisAngle, CanonicalFromQuaternion) {
    const AxisAngle aa = axis_angle_from_quat(to_quat(AxisAngle{{0, 0, -2}, Degrees(-30)}));
    // -30 about -z is +30 about +z.
    EXPECT_TRUE(VecNear(aa.axis, {0, 0, 1}, 1e-15));
    EXPECT_NEAR(Degrees(aa.angle).value, 30, 1e-12);
    // 270 about x is 90 about -x: theta stays in [0, 180].
    const AxisAngle big = axis_angle_from_quat(to_quat(AxisAngle{{1, 0, 0}, Degrees(270)}));
    EXPECT_TRUE(VecNear(big.axis, {-1, 0, 0}, 1e-15));
    EXPECT_NEAR(Degrees(big.angle).value, 90, 1e-12);
    // Identity: angle 0, the stated axis.
    const AxisAngle none = axis_angle_from_quat(Quat::identity());
    EXPECT_EQ(none.angle.value, 0.0);
    EXPECT_EQ(none.axis, (Vec3{1, 0, 0}));
    // Tiny angles keep their axis and size.
    const AxisAngle tiny = axis_angle_from_quat(to_quat(AxisAngle{{0, 1, 0}, Radians(1e-12)}));
    EXPECT_TRUE(VecNear(tiny.axis, {0, 1, 0}, 1e-15));
    EXPECT_NEAR(tiny.angle.value, 1e-12, 1e-27);
}

TEST(ExpMap, SmallAnglesAreAccurateAndContinuousAtZero) {
    for (const double theta : {1e-3, 1e-4, 5e-5, 4.9e-5, 1e-6, 1e-9, 1e-15, 1e-300}) {
        const Vec3 axis = normalized(Vec3{1, -2, 3});
        const Quat from_exp = to_quat(ExpMap{theta * axis});
        const Quat from_aa = to_quat(AxisAngle{axis, Radians(theta)});
        ASSERT_LT(norm(from_exp - from_aa), 1e-17) << theta;
        ASSERT_NEAR(norm(from_exp), 1.0, 3e-16);
    }
    EXPECT_EQ(to_quat(ExpMap{{0, 0, 0}}), Quat::identity());
}

TEST(ExpMap, ReducedKeepsTheRotationWithinPi) {
    test::Random rnd(107);
    for (int k = 0; k < 500; ++k) {
        const ExpMap e{rnd.uniform(0, 30) * rnd.unit_vector()};
        const ExpMap r = reduced(e);
        ASSERT_LE(length(r.v), kPi + 1e-12);
        ASSERT_TRUE(SameRotation(to_quat(r), to_quat(e), 1e-12));
    }
    const ExpMap e{{0, 4, 0}};  // 4 rad about y is 4 - 2 pi about y, i.e. flips
    EXPECT_TRUE(VecNear(reduced(e).v, {0, 4 - 2 * kPi, 0}, 1e-15));
    const ExpMap canonical_map = exp_from_quat(to_quat(e));
    EXPECT_LE(length(canonical_map.v), kPi);
}

TEST(Look, ParallelToTheHintIsRefused) {
    EXPECT_FALSE(look_rotation({0, 1, 0}).has_value());
    EXPECT_FALSE(look_rotation({0, -3, 0}).has_value());
    EXPECT_FALSE(look_rotation({0, 0, 0}).has_value());
    EXPECT_TRUE(look_rotation({0, 1, 0}, {0, 0, -1}).has_value());
    // Nose straight up with the hint -z: the up (+y) axis lies along -z.
    const Mat3 m = *look_rotation({0, 1, 0}, {0, 0, -1});
    EXPECT_TRUE(VecNear(m.column(1), {0, 0, -1}, 1e-15));
    EXPECT_TRUE(VecNear(m.column(2), {0, 1, 0}, 1e-15));
    EXPECT_NEAR(m.determinant(), 1.0, 1e-15);
}

// Every form of a key, as the Orientation reports it, is the same rotation.
TEST(Orientation, EveryFormOfARandomKeyIsTheSameRotation) {
    test::Random rnd(108);
    for (int k = 0; k < 1000; ++k) {
        const Orientation o = rnd.key();
        const Mat3& m = o.matrix();
        ASSERT_TRUE(is_rotation(m, 1e-12));
        ASSERT_TRUE(MatNear(to_matrix(o.quat()), m, 1e-14));
        const AxisOrder order = rnd.order();
        ASSERT_TRUE(MatNear(to_matrix(o.fixed(order)), m, 1e-13));
        ASSERT_TRUE(MatNear(to_matrix(o.euler(order)), m, 1e-13));
        ASSERT_TRUE(MatNear(to_matrix(o.axis_angle()), m, 1e-13));
        ASSERT_TRUE(MatNear(to_matrix(o.exp_map()), m, 1e-13));
        ASSERT_LE(length(o.exp_map().v), kPi + 1e-12);
    }
}

TEST(Orientation, AuthoredFormsAreKept) {
    const Orientation f(FixedAngles{AxisOrder::xyz(), Degrees(400), Degrees(10), Degrees(-200)});
    EXPECT_NEAR(Degrees(f.fixed(AxisOrder::xyz()).a).value, 400, 1e-12);  // not wrapped
    // Euler zyx (c, b, a) is the same numbers as fixed xyz (a, b, c).
    EXPECT_NEAR(Degrees(f.euler(*AxisOrder::parse("zyx")).a).value, -200, 1e-12);
    const Orientation aa(AxisAngle{{0, 0, 2}, Degrees(300)});
    EXPECT_NEAR(Degrees(aa.axis_angle().angle).value, 300, 1e-12);
    EXPECT_TRUE(VecNear(aa.axis_angle().axis, {0, 0, 1}, 0));
    const Orientation q(Quat{-2, 0, 0, 0});
    EXPECT_EQ(q.quat(), (Quat{-1, 0, 0, 0}));  // normalised, sign kept
}

}  // namespace
}  // namespace attitude
