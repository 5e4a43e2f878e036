// The chapter's section 2.1.8: orthonormalisation, decomposition of compound
// matrices, the moon-orbit round-off experiment, and the scale problem.
#include "math/decompose.hpp"
#include "math/orthonormalize.hpp"
#include "math/roundoff.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::VecNear;

Mat3 perturbed(const Mat3& m, test::Random& rnd, double amount) {
    Mat3 p = m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            p(i, j) += rnd.uniform(-amount, amount);
    return p;
}

TEST(CrossProductOrthonormalization, RestoresARotationNearTheDriftedOne) {
    test::Random rnd(401);
    for (int k = 0; k < 1000; ++k) {
        const Mat3 r = to_matrix(rnd.rotation());
        const Mat3 drifted = perturbed(r, rnd, 1e-4);
        const auto fixed = orthonormalized_cross(drifted);
        ASSERT_TRUE(fixed.has_value());
        ASSERT_LT(orthonormality_error(*fixed), 1e-14);
        ASSERT_NEAR(fixed->determinant(), 1.0, 1e-14);
        ASSERT_LT(max_abs_difference(*fixed, r), 1e-3);
        // The first column keeps its direction: the error moved to the others.
        ASSERT_TRUE(VecNear(fixed->column(0), normalized(drifted.column(0)), 1e-15));
    }
    EXPECT_TRUE(MatNear(*orthonormalized_cross(Mat3::identity()), Mat3::identity(), 0));
}

TEST(CrossProductOrthonormalization, TheChaptersLiteralOrderTurnsTheResult180Degrees) {
    // "cross-product of this [second] row and the first row" gives y x x = -z
    // for the identity, and then -z x x = -y: a half turn about x. The library
    // uses first x second instead.
    const Vec3 x{1, 0, 0}, y{0, 1, 0};
    const Vec3 third = normalized(cross(y, x));
    const Vec3 second = cross(third, x);
    const Mat3 literal = Mat3::from_columns(x, second, third);
    EXPECT_TRUE(MatNear(literal, rotation_about(Axis::X, Degrees(180)), 1e-15));
    EXPECT_TRUE(MatNear(*orthonormalized_cross(Mat3::identity()), Mat3::identity(), 0));
}

TEST(CrossProductOrthonormalization, RefusesDegenerateColumns) {
    EXPECT_FALSE(
        orthonormalized_cross(Mat3::from_rows({0, 0, 0}, {0, 1, 0}, {0, 0, 0})).has_value());
    EXPECT_FALSE(
        orthonormalized_cross(Mat3::from_columns({1, 0, 0}, {2, 0, 0}, {0, 0, 1})).has_value());
}

TEST(GramSchmidt, OrthonormalisesAndCanKeepScale) {
    test::Random rnd(402);
    for (int k = 0; k < 500; ++k) {
        const Mat3 r = to_matrix(rnd.rotation());
        const Mat3 unit = gram_schmidt(perturbed(r, rnd, 1e-3));
        ASSERT_LT(orthonormality_error(unit), 1e-14);
        // A scale applied before the rotation: columns of lengths sx, sy, sz.
        Mat3 s = Mat3::identity();
        s(0, 0) = 2, s(1, 1) = 0.5, s(2, 2) = 3;
        const Mat3 kept = gram_schmidt(perturbed(r * s, rnd, 1e-9), GramSchmidt::OrthogonalizeOnly);
        const Mat3 gram = kept.transposed() * kept;
        ASSERT_NEAR(gram(0, 1), 0.0, 1e-12);
        ASSERT_NEAR(gram(0, 2), 0.0, 1e-12);
        ASSERT_NEAR(gram(1, 2), 0.0, 1e-12);
        ASSERT_NEAR(length(kept.column(0)), 2.0, 1e-8);
        ASSERT_NEAR(length(kept.column(1)), 0.5, 1e-8);
        ASSERT_NEAR(length(kept.column(2)), 3.0, 1e-8);
    }
}

TEST(Cofactor, IsTheDeterminantTimesTheInverseTransposeAndFiniteWhenSingular) {
    test::Random rnd(404);
    for (int k = 0; k < 500; ++k) {
        Mat3 a;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                a(i, j) = rnd.uniform(-2, 2);
        // cofactor(A)^T A = det(A) I.
        ASSERT_TRUE(
            MatNear(cofactor(a).transposed() * a, a.determinant() * Mat3::identity(), 1e-12));
    }
    // Figure 2.15's collapsed halfway: no inverse, but a finite (zero) cofactor.
    const Mat3 flat = Mat3::from_rows({0, 0, 0}, {0, 1, 0}, {0, 0, 0});
    EXPECT_TRUE(is_finite(cofactor(flat)));
    // A rotation is its own cofactor.
    const Mat3 r = to_matrix(rnd.rotation());
    EXPECT_TRUE(MatNear(cofactor(r), r, 1e-15));
}

TEST(Decompose, RecoversTranslationRotationAndScaleInAnyOrder) {
    test::Random rnd(403);
    for (const AxisOrder order : AxisOrder::all()) {
        for (int k = 0; k < 100; ++k) {
            const Vec3 t{rnd.uniform(-100, 100), rnd.uniform(-100, 100), rnd.uniform(-100, 100)};
            const Mat3 r = to_matrix(rnd.rotation());
            const bool uniform = rnd.integer(0, 1) == 1;
            const double s0 = rnd.uniform(0.1, 10);
            const Vec3 s =
                uniform ? Vec3{s0, s0, s0} : Vec3{s0, rnd.uniform(0.1, 10), rnd.uniform(0.1, 10)};
            const auto d = decompose_affine(compose_affine(t, r, s), order);
            ASSERT_TRUE(d.has_value());
            ASSERT_TRUE(VecNear(d->translation, t, 0));
            ASSERT_TRUE(VecNear(d->scale, s, 1e-12 * s0 * 10));
            ASSERT_EQ(d->uniform_scale, uniform);
            ASSERT_TRUE(MatNear(d->rotation, r, 1e-12));
            ASSERT_TRUE(MatNear(to_matrix(d->angles), r, 1e-12)) << order.name();
            ASSERT_LT(d->shear_error, 1e-12);
        }
    }
}

TEST(Decompose, ScaleFactorsAreColumnLengthsNotRowLengths) {
    // For P' = R S P the columns of R S are orthogonal with lengths sx, sy, sz;
    // its rows in general are not orthogonal (the chapter says rows).
    const Mat3 r = to_matrix(to_quat(AxisAngle{normalized(Vec3{1, 2, 3}), Degrees(50)}));
    const Mat4 m = compose_affine({0, 0, 0}, r, {1, 2, 3});
    const Mat3 a = m.upper3x3();
    EXPECT_NEAR(dot(a.column(0), a.column(1)), 0.0, 1e-15);
    EXPECT_GT(std::fabs(dot(a.row(0), a.row(1))), 0.1);
    EXPECT_TRUE(VecNear(decompose_affine(m)->scale, {1, 2, 3}, 1e-14));
}

TEST(Decompose, ShearMirrorsAndBadMatricesAreReported) {
    // A scale after a rotation is a shear no rotation-and-scale reproduces.
    Mat3 s = Mat3::identity();
    s(0, 0) = 3;
    const Mat3 r = rotation_about(Axis::Z, Degrees(30));
    EXPECT_GT(decompose_affine(Mat4::affine(s * r))->shear_error, 0.1);
    // A mirror puts the sign on the z scale and keeps a proper rotation.
    Mat3 mirror = Mat3::identity();
    mirror(2, 2) = -1;
    const auto d = decompose_affine(Mat4::affine(r * mirror));
    EXPECT_EQ(d->scale.z, -1.0);
    EXPECT_NEAR(d->rotation.determinant(), 1.0, 1e-15);
    // Not affine, or singular: refused.
    Mat4 projective = Mat4::identity();
    projective(3, 2) = 1;
    EXPECT_FALSE(decompose_affine(projective).has_value());
    EXPECT_FALSE(decompose_affine(Mat4::affine(Mat3::from_rows({1, 0, 0}, {0, 0, 0}, {0, 0, 1})))
                     .has_value());
}

// Figures 2.11 to 2.13: what each approach to animating the orbit keeps and
// what it loses, float against double.
struct MoonOrbit : ::testing::Test {
    OrbitSetup setup;
    MoonOrbit() {
        setup.frames = 36000;  // a hundred orbits
        setup.sample_every = 36000;
    }
    template <class T>
    OrbitSample last(OrbitApproach a, bool orthonormalize = false) {
        OrbitSetup s = setup;
        s.orthonormalize_each_frame = orthonormalize;
        return run_orbit<T>(a, s).back();
    }
};

TEST_F(MoonOrbit, TransformingPointsLosesCoplanarity) {
    const OrbitSample f = last<float>(OrbitApproach::TransformPoints);
    const OrbitSample d = last<double>(OrbitApproach::TransformPoints);
    EXPECT_GT(f.coplanarity, 1e-4);
    EXPECT_GT(f.drift, 1e-3);
    EXPECT_LT(d.coplanarity, 1e-9);
    EXPECT_GT(f.coplanarity, 1e5 * d.coplanarity);
}

TEST_F(MoonOrbit, UpdatingTheMatrixLosesOrthonormalityButNotCoplanarity) {
    const OrbitSample f = last<float>(OrbitApproach::UpdateMatrix);
    EXPECT_GT(f.orthonormality, 1e-4);
    // One matrix for all points keeps them in one plane: only the rounding of
    // a single frame's transform remains.
    EXPECT_LT(f.coplanarity, 1e-5);
    const OrbitSample fixed = last<float>(OrbitApproach::UpdateMatrix, true);
    EXPECT_LT(fixed.orthonormality, 1e-5);
    EXPECT_LT(fixed.orthonormality, f.orthonormality / 10);
    const OrbitSample d = last<double>(OrbitApproach::UpdateMatrix);
    EXPECT_LT(d.orthonormality, 1e-11);
}

TEST_F(MoonOrbit, RebuildingFromTheAngleKeepsARigidMatrixButTheAngleDrifts) {
    const OrbitSample f = last<float>(OrbitApproach::RebuildFromAngle);
    EXPECT_LT(f.orthonormality, 1e-6);
    EXPECT_LT(f.coplanarity, 1e-5);
    // The accumulated float angle has drifted: the moon is off its exact
    // position even though its shape is intact.
    EXPECT_GT(f.drift, 1e-3);
    const OrbitSample d = last<double>(OrbitApproach::RebuildFromAngle);
    EXPECT_LT(d.drift, 1e-7);
    EXPECT_LT(d.orthonormality, 1e-14);
}

TEST_F(MoonOrbit, SamplesAreTakenWhereAsked) {
    OrbitSetup s = setup;
    s.frames = 1000;
    s.sample_every = 300;
    const auto samples = run_orbit<double>(OrbitApproach::TransformPoints, s);
    ASSERT_EQ(samples.size(), 4u);
    EXPECT_EQ(samples[0].frame, 300);
    EXPECT_EQ(samples[3].frame, 1000);
}

TEST(Scale, FlightSimulatorDatabaseOutgrowsFloat) {
    // 5000 miles in inches, as the chapter computes it.
    const double span = 5000.0 * 5280 * 12;
    EXPECT_EQ(span, 3.168e8);
    // Float spacing at that magnitude is 32 inches: a tenth of an inch is lost.
    const float big = static_cast<float>(span);
    EXPECT_EQ(static_cast<float>(span + 0.1), big);
    EXPECT_EQ(std::nextafter(big, 1e30f) - big, 32.0f);
    EXPECT_NE(span + 0.1, span);
    // Rendering relative to the camera: subtract in double, then go to float.
    const double eye = span, detail = span + 0.1;
    EXPECT_NEAR(static_cast<float>(detail - eye), 0.1f, 1e-6f);
}

}  // namespace
}  // namespace attitude
