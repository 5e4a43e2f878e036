// Properties over thousands of seeded random key pairs in random authored forms.
#include "math/interpolate.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;

constexpr int kPairs = 3000;

TEST(Properties, EveryMethodReturnsBothKeysAtZeroAndOne) {
    test::Random rnd(1);
    for (int k = 0; k < kPairs; ++k) {
        const Orientation k0 = rnd.key(), k1 = rnd.key();
        const InterpolationOptions options{
            rnd.order(), rnd.integer(0, 1) ? QuatPath::LongWay : QuatPath::Shortest};
        for (Method m : kAllMethods) {
            const Interpolated a = interpolate(m, k0, k1, 0.0, options);
            const Interpolated b = interpolate(m, k0, k1, 1.0, options);
            ASSERT_TRUE(MatNear(a.matrix, k0.matrix(), 1e-12)) << method_id(m) << " pair " << k;
            ASSERT_TRUE(MatNear(b.matrix, k1.matrix(), 1e-12)) << method_id(m) << " pair " << k;
        }
    }
}

TEST(Properties, EveryMethodIsFiniteAndEveryRotationMethodIsARotation) {
    test::Random rnd(2);
    for (int k = 0; k < kPairs; ++k) {
        const Orientation k0 = rnd.key(), k1 = rnd.key();
        const double t = rnd.uniform(0, 1);
        for (Method m : kAllMethods) {
            const Interpolated r = interpolate(m, k0, k1, t);
            ASSERT_TRUE(is_finite(r.matrix) && is_finite(r.quat)) << method_id(m);
            ASSERT_NEAR(norm(r.quat), 1.0, 1e-14) << method_id(m);
            if (m != Method::MatrixLerp) {
                ASSERT_TRUE(is_rotation(r.matrix, 1e-12)) << method_id(m) << " pair " << k;
                ASSERT_TRUE(MatNear(to_matrix(r.quat), r.matrix, 1e-12)) << method_id(m);
            }
        }
    }
}

TEST(Properties, SlerpStaysUnitAndMovesAtConstantSpeedAlongTheGeodesic) {
    test::Random rnd(3);
    for (int k = 0; k < kPairs; ++k) {
        const Quat q0 = rnd.rotation(), q1 = rnd.rotation();
        const bool long_way = rnd.integer(0, 1) == 1;
        const auto path = [&](double t) {
            return long_way ? slerp_long_way(q0, q1, t) : slerp(q0, q1, t);
        };
        // Total turn: the rotation between the keys, or its complement the long way.
        const double shortest = rotation_angle_between(q0, q1).value;
        const double total = long_way ? 2 * std::numbers::pi - shortest : shortest;
        Quat previous = q0;
        for (int i = 1; i <= 16; ++i) {
            const double t = i / 16.0;
            const Quat q = path(t);
            ASSERT_NEAR(norm(q), 1.0, 4e-15);
            // Equal steps turn equal angles, t * total from K0 (along the arc,
            // measured on the 4D sphere to stay valid past 180 degrees).
            const double from_start = 4 * std::atan2(norm(q - q0), norm(q + q0));
            ASSERT_NEAR(from_start, t * total, 1e-12) << "pair " << k << " t " << t;
            ASSERT_NEAR(4 * std::atan2(norm(q - previous), norm(q + previous)), total / 16, 1e-12);
            // On the geodesic: q lies in the plane of q0 and q1 in 4D.
            const Quat q1s = long_way ? (dot(q0, q1) > 0 ? -q1 : q1) : (dot(q0, q1) < 0 ? -q1 : q1);
            const Quat perp = q1s - dot(q1s, q0) * q0;
            if (norm(perp) > 1e-6) {
                const Quat e = (1 / norm(perp)) * perp;
                ASSERT_NEAR(dot(q, q0) * dot(q, q0) + dot(q, e) * dot(q, e), 1.0, 1e-13);
            }
            previous = q;
        }
    }
}

TEST(Properties, MatrixLerpDeterminantAndOrthonormalityErrorFollowTheirClosedForms) {
    // With D = M0ᵀ M1 a turn by phi, (1 - t) M0 + t M1 = M0 ((1 - t) I + t D):
    // det = (1 - t)² + t² + 2 t (1 - t) cos(phi) and
    // ‖MᵀM − I‖_F = 2 sqrt(2) t (1 - t) (1 - cos(phi)).
    test::Random rnd(4);
    for (int k = 0; k < kPairs; ++k) {
        const Quat q0 = rnd.rotation(), q1 = rnd.rotation();
        const double t = rnd.uniform(0, 1);
        const Mat3 m = matrix_lerp(to_matrix(q0), to_matrix(q1), t);
        const double c = std::cos(rotation_angle_between(q0, q1).value);
        ASSERT_NEAR(m.determinant(), (1 - t) * (1 - t) + t * t + 2 * t * (1 - t) * c, 1e-13);
        ASSERT_NEAR(orthonormality_error(m), 2 * std::sqrt(2.0) * t * (1 - t) * (1 - c), 1e-13);
    }
}

TEST(Properties, NearIdenticalAndAntipodalKeysGiveFiniteResults) {
    test::Random rnd(5);
    for (int k = 0; k < kPairs / 3; ++k) {
        const Quat q = rnd.rotation();
        const double eps = std::pow(10.0, -rnd.uniform(0, 16));
        const Quat near = normalized(q * to_quat(AxisAngle{rnd.unit_vector(), Radians(eps)}));
        const std::array<Orientation, 4> partners = {
            Orientation(near), Orientation(-q), Orientation(q),
            Orientation(to_matrix(q) * rotation_about(Axis::Z, Radians(std::numbers::pi)))};
        for (const Orientation& other : partners) {
            for (Method m : kAllMethods) {
                for (QuatPath path : {QuatPath::Shortest, QuatPath::LongWay}) {
                    for (double t : {0.0, 0.5, 0.73, 1.0}) {
                        const Interpolated r =
                            interpolate(m, Orientation(q), other, t, {AxisOrder::xyz(), path});
                        ASSERT_TRUE(is_finite(r.matrix) && is_finite(r.quat)) << method_id(m);
                    }
                }
            }
        }
    }
}

TEST(Properties, AllMethodsAgreeWhenBothKeysTurnAboutOneAxisFromTheIdentity) {
    // From the identity about a fixed axis by less than 180 degrees, slerp,
    // axis-angle and exp-map lerp all follow the same path: the rotation about
    // that axis at constant speed.
    test::Random rnd(6);
    for (int k = 0; k < 500; ++k) {
        const Vec3 axis = rnd.unit_vector();
        const Orientation k0(AxisAngle{axis, Radians(0)});
        const Orientation k1(AxisAngle{axis, Radians(rnd.uniform(0.01, 3.1))});
        const double t = rnd.uniform(0, 1);
        const Interpolated s = interpolate(Method::Slerp, k0, k1, t);
        for (Method m : {Method::AxisAngleLerp, Method::ExpMapLerp}) {
            ASSERT_TRUE(SameRotation(interpolate(m, k0, k1, t).quat, s.quat, 1e-13))
                << method_id(m);
        }
    }
}

}  // namespace
}  // namespace attitude
