// The display pipeline of SPEC section 2.
#include "math/pipeline.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::VecNear;

TEST(Observer, FrameOfEq2_1) {
    // Looking along +z from the origin with y up: u (the image's right) is
    // world -x, because world space is right-handed and eye space left-handed.
    const auto b = view_basis({{0, 0, 0}, {0, 0, 5}});
    ASSERT_TRUE(b.has_value());
    EXPECT_TRUE(VecNear(b->u, {-1, 0, 0}, 0));
    EXPECT_TRUE(VecNear(b->v, {0, 1, 0}, 0));
    EXPECT_TRUE(VecNear(b->w, {0, 0, 1}, 0));
    EXPECT_FALSE(b->degenerate_up);
}

TEST(Observer, UpHintNeedNotBePerpendicularEq2_2) {
    const auto b = view_basis({{0, 0, 0}, {0, -1, 1}, UpHint{{0, 1, 0}}});
    ASSERT_TRUE(b.has_value());
    EXPECT_NEAR(dot(b->v, b->w), 0.0, 1e-16);
    EXPECT_NEAR(dot(b->u, b->w), 0.0, 1e-16);
    EXPECT_GT(b->v.y, 0.0);  // still "up"
    EXPECT_TRUE(VecNear(b->v, normalized(Vec3{0, 1, 1}), 1e-15));
}

TEST(Observer, TiltRollsTheHeadCounterClockwise) {
    const auto b = view_basis({{0, 0, 0}, {0, 0, 5}, HeadTilt{Degrees(90)}});
    ASSERT_TRUE(b.has_value());
    // Rolled a quarter turn counter-clockwise, up points to the old left (+x).
    EXPECT_TRUE(VecNear(b->v, {1, 0, 0}, 1e-15));
    EXPECT_TRUE(VecNear(b->u, {0, 1, 0}, 1e-15));
}

TEST(Observer, StraightDownIsFiniteAndReported) {
    for (const Vec3 coi : {Vec3{0, -10, 0}, Vec3{0, 10, 0}, Vec3{1e-12, -10, 0}}) {
        const auto b = view_basis({{0, 0, 0}, coi});
        ASSERT_TRUE(b.has_value());
        EXPECT_TRUE(b->degenerate_up);
        EXPECT_TRUE(is_finite(b->u) && is_finite(b->v));
        EXPECT_NEAR(length(b->u), 1.0, 1e-15);
        EXPECT_NEAR(dot(b->u, b->w), 0.0, 1e-15);
        EXPECT_NEAR(dot(b->v, b->w), 0.0, 1e-15);
    }
    // The stated fallback: looking down with y up, the image's top is world +z.
    const auto down = view_basis({{0, 10, 0}, {0, 0, 0}});
    EXPECT_TRUE(VecNear(down->v, {0, 0, 1}, 1e-15));
    EXPECT_EQ(down->up_used, (Vec3{0, 0, 1}));
    // With last frame's u, the viewer keeps it.
    const auto kept = view_basis({{0, 10, 0}, {0, 0, 0}}, Vec3{0.6, 0, 0.8});
    EXPECT_TRUE(VecNear(kept->u, {0.6, 0, 0.8}, 1e-15));
    // No direction at all is refused.
    EXPECT_FALSE(view_basis({{1, 2, 3}, {1, 2, 3}}).has_value());
}

TEST(Observer, UpVectorFlipsPassingOverTheCoiFigure2_2) {
    // The observer arcs over the COI in the yz plane; just before and just
    // after the top, u has turned by 180 degrees.
    const auto at = [](double angle) {
        return view_basis({{0, 10 * std::cos(angle), 10 * std::sin(angle)}, {0, 0, 0}});
    };
    const auto before = at(0.001), after = at(-0.001);
    ASSERT_TRUE(before && after);
    EXPECT_NEAR(dot(before->u, after->u), -1.0, 1e-12);
}

TEST(WorldToEye, TranslatesThenRotatesWithDeterminantMinusOne) {
    test::Random rnd(301);
    for (int k = 0; k < 500; ++k) {
        const Vec3 eye{rnd.uniform(-9, 9), rnd.uniform(-9, 9), rnd.uniform(-9, 9)};
        const Vec3 coi = eye + rnd.uniform(0.5, 20) * rnd.unit_vector();
        const auto b = view_basis({eye, coi, UpHint{rnd.unit_vector()}});
        ASSERT_TRUE(b.has_value());
        const Mat4 m = world_to_eye(*b, eye);
        ASSERT_NEAR(m.upper3x3().determinant(), -1.0, 1e-12);
        ASSERT_TRUE(VecNear(m.transform_point(eye), {0, 0, 0}, 1e-12));
        // The COI is straight ahead on +z at its distance.
        ASSERT_TRUE(VecNear(m.transform_point(coi), {0, 0, length(coi - eye)}, 1e-12));
    }
}

struct Frustum : ::testing::Test {
    const Perspective p{Degrees(60), FovAxis::Vertical, 16.0 / 9.0, 0.5, 40.0};
    const Mat4 clip = eye_to_clip(p);
    Vec3 ndc(Vec3 e) const {
        const Vec4 c = clip * Vec4{e.x, e.y, e.z, 1};
        return {c.x / c.w, c.y / c.w, c.z / c.w};
    }
};

TEST_F(Frustum, NearMapsToZeroFarToOneCornersToPlusMinusOne) {
    const double t = std::tan(Radians(Degrees(30)).value);
    for (const double z : {p.near, p.far, 3.0}) {
        const double y = z * t, x = y * p.aspect;  // the frustum's corner at depth z
        EXPECT_TRUE(VecNear(ndc({x, y, z}), {1, 1, ndc({0, 0, z}).z}, 1e-14));
        EXPECT_TRUE(VecNear(ndc({-x, -y, z}), {-1, -1, ndc({0, 0, z}).z}, 1e-14));
    }
    EXPECT_NEAR(ndc({0, 0, p.near}).z, 0.0, 1e-15);
    EXPECT_NEAR(ndc({0, 0, p.far}).z, 1.0, 1e-15);
    // Depth increases with distance.
    EXPECT_LT(ndc({0, 0, 1}).z, ndc({0, 0, 2}).z);
    // The chapter's w = z_e tan(phi).
    EXPECT_NEAR((clip * Vec4{0, 0, 7, 1}).w, 7 * t, 1e-15);
}

TEST_F(Frustum, RandomPointsInsideTheVolumeLandInTheNdcBox) {
    test::Random rnd(302);
    const double t = std::tan(Radians(Degrees(30)).value);
    for (int k = 0; k < 5000; ++k) {
        const double z = rnd.uniform(p.near, p.far);
        const Vec3 e{rnd.uniform(-1, 1) * z * t * p.aspect, rnd.uniform(-1, 1) * z * t, z};
        const Vec3 n = ndc(e);
        ASSERT_LE(std::fabs(n.x), 1.0 + 1e-12);
        ASSERT_LE(std::fabs(n.y), 1.0 + 1e-12);
        ASSERT_GE(n.z, -1e-12);
        ASSERT_LE(n.z, 1.0 + 1e-12);
    }
}

TEST(Screen, CornersAndCentreLandWhereSpecSays) {
    const Viewport vp{640, 480};
    const Mat4 s = image_to_screen(vp);
    EXPECT_TRUE(VecNear(s.transform_point({-1, 1, 0.3}), {0, 0, 0.3}, 0));      // top-left
    EXPECT_TRUE(VecNear(s.transform_point({1, -1, 0.3}), {640, 480, 0.3}, 0));  // bottom-right
    EXPECT_TRUE(VecNear(s.transform_point({0, 0, 0}), {320, 240, 0}, 0));       // centre
    // The centre of pixel (0, 0) is at (0.5, 0.5).
    EXPECT_TRUE(
        VecNear(s.transform_point({-1 + 1.0 / 640, 1 - 1.0 / 480, 0}), {0.5, 0.5, 0}, 1e-12));
}

TEST(RunPipeline, ChainsTheStagesAndFlagsTheViewVolume) {
    const Vec3 eye{0, 0, -10};
    StageMatrices st;
    st.object_to_world = Mat4::affine(rotation_about(Axis::Y, Degrees(90)), {0, 0, 0});
    st.world_to_eye = world_to_eye(*view_basis({eye, {0, 0, 0}}), eye);
    st.eye_to_clip = eye_to_clip({Degrees(90), FovAxis::Vertical, 2.0, 1.0, 100.0});
    const Viewport vp{200, 100};

    const PipelinePoint centre = run_pipeline(st, vp, {0, 0, 0});
    EXPECT_TRUE(centre.inside);
    EXPECT_TRUE(VecNear(centre.eye, {0, 0, 10}, 1e-15));
    EXPECT_TRUE(VecNear(*centre.screen, {100, 50, centre.ndc->z}, 1e-12));

    // The object's +z (nose) turned 90 about y points to world +x, which is the
    // image's left when looking along +z.
    const PipelinePoint nose = run_pipeline(st, vp, {0, 0, 1});
    EXPECT_TRUE(VecNear(nose.world, {1, 0, 0}, 1e-15));
    EXPECT_LT(nose.screen->x, 100);

    // Object (20, 0, 0) is world (0, 0, -20): behind the observer.
    const PipelinePoint behind = run_pipeline(st, vp, {20, 0, 0});
    EXPECT_TRUE(VecNear(behind.world, {0, 0, -20}, 1e-14));
    EXPECT_FALSE(behind.inside);
    EXPECT_FALSE(behind.ndc.has_value());
    EXPECT_FALSE(behind.screen.has_value());
    const PipelinePoint beyond = run_pipeline(st, vp, {-200, 0, 0});  // world (0, 0, 200)
    EXPECT_FALSE(beyond.inside);
    EXPECT_GT(beyond.ndc->z, 1.0);
}

TEST(StageMatrices, UploadIsColumnMajor) {
    Mat4 m;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            m(i, j) = 10 * i + j;
    const auto f = m.to_column_major_float();
    EXPECT_EQ(f[1], 10.0f);   // column 0, row 1
    EXPECT_EQ(f[4], 1.0f);    // column 1, row 0
    EXPECT_EQ(f[14], 23.0f);  // column 3, row 2: the z translation
}

}  // namespace
}  // namespace attitude
