// The chapter's quaternion algebra, Eqs 2.24 to 2.33.
#include "math/rotation.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;
using test::VecNear;

TEST(Quaternion, ProductOfEq2_24) {
    // [s1, v1][s2, v2] = [s1 s2 - v1.v2, s1 v2 + s2 v1 + v1 x v2], by hand.
    const Quat a{1, 2, 3, 4}, b{5, 6, 7, 8};
    const Quat p = a * b;
    EXPECT_EQ(p.w, 1 * 5 - (2 * 6 + 3 * 7 + 4 * 8));
    // s1 v2 + s2 v1 = (6, 7, 8) + 5 (2, 3, 4) = (16, 22, 28); v1 x v2 = (-4, 8, -4).
    EXPECT_EQ(p.vector(), (Vec3{12, 30, 24}));
}

TEST(Quaternion, AssociativeNotCommutative) {
    test::Random rnd(7);
    for (int k = 0; k < 200; ++k) {
        const Quat a = rnd.rotation(), b = rnd.rotation(), c = rnd.rotation();
        EXPECT_LT(norm((a * b) * c - a * (b * c)), 1e-15);
    }
    const Quat i{0, 1, 0, 0}, j{0, 0, 1, 0};
    EXPECT_EQ(i * j, (Quat{0, 0, 0, 1}));
    EXPECT_EQ(j * i, (Quat{0, 0, 0, -1}));
}

TEST(Quaternion, PureProductIsCrossForOrthogonalVectorsEq2_25) {
    const Vec3 v1{1, 2, 0}, v2{-2, 1, 5};
    ASSERT_EQ(dot(v1, v2), 0.0);
    EXPECT_EQ(Quat::pure(v1) * Quat::pure(v2), Quat::pure(cross(v1, v2)));
}

TEST(Quaternion, IdentityEq2_26AndInverseEq2_27) {
    const Quat q{0.3, -1.2, 2.0, 0.5};  // not unit on purpose
    EXPECT_EQ(q * Quat::identity(), q);
    const Quat qi = inverted(q);
    EXPECT_LT(norm(q * qi - Quat::identity()), 1e-15);
    EXPECT_LT(norm(qi * q - Quat::identity()), 1e-15);
    // Eq 2.27: [s, -v] / ‖q‖².
    const double n2 = dot(q, q);
    EXPECT_LT(norm(qi - Quat{q.w / n2, -q.x / n2, -q.y / n2, -q.z / n2}), 1e-16);
}

TEST(Quaternion, UnitEq2_28) {
    const Quat u = normalized(Quat{1, 1, 1, 1});
    EXPECT_DOUBLE_EQ(norm(u), 1.0);
    EXPECT_EQ(u, (Quat{0.5, 0.5, 0.5, 0.5}));
}

TEST(Quaternion, FromAxisAngleEq2_29) {
    const Quat q = to_quat(AxisAngle{{0, 0, 1}, Degrees(90)});
    EXPECT_TRUE(SameRotation(
        q, Quat{std::cos(std::numbers::pi / 4), 0, 0, std::sin(std::numbers::pi / 4)}, 1e-16));
    // 90 degrees about z takes x to y (counter-clockwise seen from +z).
    EXPECT_TRUE(VecNear(rotate(q, {1, 0, 0}), {0, 1, 0}, 1e-15));
    EXPECT_TRUE(MatNear(to_matrix(q), rotation_about(Axis::Z, Degrees(90)), 1e-15));
}

TEST(Quaternion, NegatedIsTheSameRotationEq2_30) {
    test::Random rnd(30);
    for (int k = 0; k < 500; ++k) {
        const Quat q = rnd.rotation();
        ASSERT_TRUE(MatNear(to_matrix(q), to_matrix(-q), 1e-15));
        const Vec3 v = rnd.unit_vector();
        ASSERT_TRUE(VecNear(rotate(q, v), rotate(-q, v), 1e-15));
        // -q is the rotation by -theta about -A, i.e. by 360 - theta about A.
        const AxisAngle aa = axis_angle_from_quat(q);
        const Quat other = to_quat(AxisAngle{-aa.axis, Radians(-aa.angle.value)});
        ASSERT_TRUE(SameRotation(other, q, 1e-15));
        // Eq 2.30's other line: -q is QuatRot(360 - theta, -A).
        const Quat other_way =
            to_quat(AxisAngle{-aa.axis, Radians(2 * std::numbers::pi - aa.angle.value)});
        ASSERT_LT(norm(other_way + canonical(q)), 1e-14);
        // canonical() picks one of the pair.
        ASSERT_EQ(canonical(q), canonical(-q));
    }
}

TEST(Quaternion, RotationOfAVectorEq2_31MatchesTheMatrix) {
    test::Random rnd(31);
    for (int k = 0; k < 500; ++k) {
        const Quat q = rnd.rotation();
        const Vec3 v = rnd.uniform(0.1, 10) * rnd.unit_vector();
        ASSERT_TRUE(VecNear(rotate(q, v), to_matrix(q) * v, 1e-13));
        // Scale divides out of q v q^-1.
        ASSERT_TRUE(VecNear(rotate(3.5 * q, v), rotate(q, v), 1e-13));
    }
}

TEST(Quaternion, ConcatenationEq2_32) {
    test::Random rnd(32);
    for (int k = 0; k < 500; ++k) {
        const Quat p = rnd.rotation(), q = rnd.rotation();
        const Vec3 v = rnd.unit_vector();
        // Rot_q(Rot_p(v)) = Rot_qp(v), and the matrices multiply the same way.
        ASSERT_TRUE(VecNear(rotate(q, rotate(p, v)), rotate(q * p, v), 1e-14));
        ASSERT_TRUE(VecNear(rotate(then(p, q), v), rotate(q * p, v), 0.0));
        ASSERT_TRUE(MatNear(to_matrix(q * p), to_matrix(q) * to_matrix(p), 1e-14));
    }
}

TEST(Quaternion, InverseUndoesEq2_33) {
    // The chapter prints q^-1 (q v p^-1) q; the mathematics is q^-1 (q v q^-1) q.
    test::Random rnd(33);
    for (int k = 0; k < 500; ++k) {
        const Quat q = rnd.rotation();
        const Vec3 v = rnd.unit_vector();
        ASSERT_TRUE(VecNear(rotate(inverted(q), rotate(q, v)), v, 1e-15));
    }
}

}  // namespace
}  // namespace attitude
