// A second opinion from GLM where it computes the same thing. The conventions
// differ in places; each test says how, and converts before comparing. GLM is
// column-major (m[col][row]); ours is row-major (m(row, col)).
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>

#include "math/interpolate.hpp"
#include "math/pipeline.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;

glm::dquat to_glm(Quat q) {
    return glm::dquat(q.w, q.x, q.y, q.z);
}  // GLM's constructor is (w, x, y, z)
Quat from_glm(glm::dquat q) {
    return {q.w, q.x, q.y, q.z};
}
Mat3 from_glm(const glm::dmat3& g) {
    Mat3 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            m(i, j) = g[j][i];
    return m;
}
Mat4 from_glm(const glm::dmat4& g) {
    Mat4 m;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            m(i, j) = g[j][i];
    return m;
}
glm::dmat3 to_glm(const Mat3& m) {
    glm::dmat3 g;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            g[j][i] = m(i, j);
    return g;
}
double max_abs(const Mat4& a, const Mat4& b) {
    double d = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            d = std::max(d, std::fabs(a(i, j) - b(i, j)));
    return d;
}

TEST(Glm, SlerpTakesTheShortPathLikeOurs) {
    // glm::slerp negates y when dot < 0, like our slerp(); glm::mix does not.
    test::Random rnd(201);
    for (int k = 0; k < 2000; ++k) {
        const Quat q0 = rnd.rotation(), q1 = rnd.rotation();
        if (std::fabs(dot(q0, q1)) > 0.999) continue;  // GLM switches to lerp there
        const double t = rnd.uniform(0, 1);
        const Quat ours = slerp(q0, q1, t);
        const Quat theirs = from_glm(glm::slerp(to_glm(q0), to_glm(q1), t));
        ASSERT_LT(norm(ours - theirs), 1e-12) << test::str(ours) << " vs " << test::str(theirs);
    }
}

TEST(Glm, QuaternionMatrixConversionsAgree) {
    test::Random rnd(202);
    for (int k = 0; k < 2000; ++k) {
        const Quat q = rnd.rotation();
        ASSERT_TRUE(MatNear(to_matrix(q), from_glm(glm::mat3_cast(to_glm(q))), 4e-15));
        const Mat3 m = to_matrix(q);
        ASSERT_TRUE(SameRotation(quat_from_matrix(m), from_glm(glm::quat_cast(to_glm(m))), 1e-14));
        const AxisAngle aa{rnd.unit_vector(), Radians(rnd.uniform(-6, 6))};
        ASSERT_TRUE(SameRotation(
            to_quat(aa),
            from_glm(glm::angleAxis(aa.angle.value, glm::dvec3(aa.axis.x, aa.axis.y, aa.axis.z))),
            1e-15));
    }
}

TEST(Glm, EulerAngleMatricesAgree) {
    // glm::eulerAngleXYZ(a, b, c) is X * Y * Z: our Euler xyz (a, b, c), which
    // is our fixed zyx (c, b, a) by Eq 2.23. Likewise for ZYX.
    test::Random rnd(203);
    const AxisOrder zyx = *AxisOrder::parse("zyx");
    for (int k = 0; k < 1000; ++k) {
        const double a = rnd.uniform(-3, 3), b = rnd.uniform(-1.5, 1.5), c = rnd.uniform(-3, 3);
        const Mat3 glm_xyz = from_glm(glm::dmat3(glm::eulerAngleXYZ(a, b, c)));
        ASSERT_TRUE(
            MatNear(to_matrix(EulerAngles{AxisOrder::xyz(), Radians(a), Radians(b), Radians(c)}),
                    glm_xyz, 1e-15));
        ASSERT_TRUE(MatNear(to_matrix(FixedAngles{zyx, Radians(c), Radians(b), Radians(a)}),
                            glm_xyz, 1e-15));
        const Mat3 glm_zyx = from_glm(glm::dmat3(glm::eulerAngleZYX(a, b, c)));
        ASSERT_TRUE(MatNear(to_matrix(EulerAngles{zyx, Radians(a), Radians(b), Radians(c)}),
                            glm_zyx, 1e-15));
        // And the extraction: glm::extractEulerAngleXYZ returns our Euler xyz angles.
        double ga = 0, gb = 0, gc = 0;
        glm::extractEulerAngleXYZ(glm::dmat4(to_glm(to_matrix(EulerAngles{
                                      AxisOrder::xyz(), Radians(a), Radians(b), Radians(c)}))),
                                  ga, gb, gc);
        const EulerAngles ours = euler_from_matrix(glm_xyz, AxisOrder::xyz());
        ASSERT_NEAR(ours.a.value, ga, 1e-12);
        ASSERT_NEAR(ours.b.value, gb, 1e-12);
        ASSERT_NEAR(ours.c.value, gc, 1e-12);
    }
}

TEST(Glm, WorldToEyeIsLookAtRHWithZFlipped) {
    // GLM's lookAtRH keeps eye space right-handed, looking down -z, rows
    // (s, u, -f) with s = f x up. Ours is the chapter's left-handed eye space
    // looking down +z, rows (u, v, w) with u = w x UP: the same s and u, and
    // w = f. So ours = diag(1, 1, -1) * lookAtRH: the chapter's "finally, the
    // z-axis is flipped". (lookAtLH would assume a left-handed world.)
    test::Random rnd(204);
    Mat4 flip = Mat4::identity();
    flip(2, 2) = -1;
    for (int k = 0; k < 1000; ++k) {
        const Vec3 eye{rnd.uniform(-50, 50), rnd.uniform(-50, 50), rnd.uniform(-50, 50)};
        const Vec3 coi{rnd.uniform(-50, 50), rnd.uniform(-50, 50), rnd.uniform(-50, 50)};
        const Vec3 up = rnd.unit_vector();
        const auto basis = view_basis({eye, coi, UpHint{up}});
        ASSERT_TRUE(basis.has_value());
        const Mat4 ours = world_to_eye(*basis, eye);
        const Mat4 theirs =
            from_glm(glm::lookAtRH(glm::dvec3(eye.x, eye.y, eye.z), glm::dvec3(coi.x, coi.y, coi.z),
                                   glm::dvec3(up.x, up.y, up.z)));
        ASSERT_LT(max_abs(ours, flip * theirs), 1e-12);
        ASSERT_NEAR(ours.upper3x3().determinant(), -1.0, 1e-12);
    }
}

TEST(Glm, PerspectiveIsPerspectiveLH_ZOTimesTanHalfAngle) {
    // The chapter's form puts z_e tan(phi) in w; GLM's perspectiveLH_ZO puts
    // z_e. Same image after the divide; the matrices differ by tan(phi).
    test::Random rnd(205);
    for (int k = 0; k < 1000; ++k) {
        const double fov = rnd.uniform(0.05, 3.0), aspect = rnd.uniform(0.2, 5),
                     n = rnd.uniform(0.01, 10);
        const double f = n + rnd.uniform(0.1, 1000);
        const Mat4 ours = eye_to_clip({Radians(fov), FovAxis::Vertical, aspect, n, f});
        const Mat4 glm_p = from_glm(glm::perspectiveLH_ZO(fov, aspect, n, f));
        Mat4 scaled = glm_p;
        for (auto& row : scaled.m)
            for (double& v : row)
                v *= std::tan(fov / 2);
        ASSERT_LT(max_abs(ours, scaled), 1e-9 * std::max(1.0, f));

        // A horizontal angle of view is the vertical one with
        // tan(v/2) = tan(h/2) / aspect.
        const double vertical = 2 * std::atan(std::tan(fov / 2) / aspect);
        const Mat4 horizontal = eye_to_clip({Radians(fov), FovAxis::Horizontal, aspect, n, f});
        const Vec4 p{rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(n, f), 1};
        const Vec4 a = horizontal * p;
        const Vec4 b = from_glm(glm::perspectiveLH_ZO(vertical, aspect, n, f)) * p;
        ASSERT_NEAR(a.x / a.w, b.x / b.w, 1e-9);
        ASSERT_NEAR(a.y / a.w, b.y / b.w, 1e-9);
        ASSERT_NEAR(a.z / a.w, b.z / b.w, 1e-9);
    }
}

}  // namespace
}  // namespace attitude
